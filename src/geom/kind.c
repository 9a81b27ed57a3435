/* kind.c - the lattice kinds and orientations as parameters (lattice.h):
 * names, dimension, loop size, cube edge and spacings, and whether an
 * orientation is the default one turned about z. */
#include "netfrac/lattice.h"

#include <math.h>
#include <string.h>

#include "geom/builders.h"
#include "netfrac/status.h"

#define SQRT3 1.7320508075688772935

/* Every kind, in enum order: its name (network.lattice), its dimension and
 * the strands of its smallest closed loop (n_loop). */
static const struct {
    const char *name;
    int dim, n_loop;
} kinds[] = {
    [NF_LATTICE_TRIANGULAR] = {"triangular", 2, 3},
    [NF_LATTICE_SQUARE] = {"square", 2, 4},
    [NF_LATTICE_HEXAGONAL] = {"hexagonal", 2, 6},
    [NF_LATTICE_SIMPLE_CUBIC] = {"simple_cubic", 3, 4},
    [NF_LATTICE_BCC] = {"bcc", 3, 4},
    [NF_LATTICE_DIAMOND] = {"diamond", 3, 6},
};
#define N_KINDS ((int)(sizeof kinds / sizeof kinds[0]))

static int known(nf_lattice_kind kind) {
    return (int)kind >= 0 && (int)kind < N_KINDS;
}

const char *nf_lattice_name(nf_lattice_kind kind) {
    return known(kind) ? kinds[kind].name : "unknown";
}

int nf_lattice_by_name(const char *name) {
    for (int k = 0; k < N_KINDS; k++)
        if (!strcmp(name, kinds[k].name)) return k;
    return -1;
}

int nf_lattice_n_loop(nf_lattice_kind kind) {
    return known(kind) ? kinds[kind].n_loop : 0;
}

int nf_lattice_dim(nf_lattice_kind kind) {
    return known(kind) ? kinds[kind].dim : 0;
}

double nf_lattice_cube_edge(nf_lattice_kind kind, double L0) {
    switch (kind) {
    case NF_LATTICE_SIMPLE_CUBIC:
        return L0;
    case NF_LATTICE_BCC:
        return 2.0 * L0 / SQRT3;
    case NF_LATTICE_DIAMOND:
        return 4.0 * L0 / SQRT3;
    default:
        return NAN;
    }
}

double nf_lattice_layer_spacing(nf_lattice_kind kind, double L0) {
    switch (kind) {
    case NF_LATTICE_TRIANGULAR:
        return 0.5 * SQRT3 * L0;
    case NF_LATTICE_SQUARE:
        return L0;
    case NF_LATTICE_HEXAGONAL:
        return 1.5 * L0;
    case NF_LATTICE_SIMPLE_CUBIC:
        return L0;
    case NF_LATTICE_BCC:
    case NF_LATTICE_DIAMOND:
        return L0 / SQRT3; /* a/2, a/4 */
    }
    return NAN;
}

double nf_lattice_row_spacing(nf_lattice_kind kind, double L0) {
    if (nf_lattice_dim(kind) == 3) return nf_lattice_cube_edge(kind, L0);
    return kind == NF_LATTICE_HEXAGONAL ? SQRT3 * L0 : L0;
}

int nf_lattice_about_z(const nf_lattice_params *p) {
    const int *n = p->plane, *t = p->front;
    int plane_y = !n[0] && !n[2], front_z = !t[0] && !t[1];
    return plane_y && front_z && n[1] >= 0 && t[2] >= 0;
}

/* A tilt (crack plane or front other than the default) needs a 3D lattice;
 * so does a zero-free index triple that is not the default. */
int nf_lattice_check_orientation(const nf_lattice_params *p) {
    if (nf_lattice_dim(p->kind) == 3 || nf_lattice_about_z(p)) return NF_OK;
    return nf_error(NF_EINVAL,
                    "network.crack_plane = '%d %d %d', network.crack_front = '%d %d %d' "
                    "with network.lattice = %s: a 2D lattice has the crack plane "
                    "(0 1 0) and front [0 0 1] only (turn it with network.angle)",
                    p->plane[0], p->plane[1], p->plane[2], p->front[0], p->front[1],
                    p->front[2], nf_lattice_name(p->kind));
}

/* kind.c - the lattice kinds and orientations as parameters (lattice.h):
 * names, dimension, loop size, cube edge and spacings, and whether an
 * orientation is the default one turned about z. */
#include "netfrac/lattice.h"

#include <math.h>
#include <string.h>

#include "geom/builders.h"
#include "netfrac/status.h"

#define SQRT3 1.7320508075688772935

const char *nf_lattice_name(nf_lattice_kind kind) {
    switch (kind) {
    case NF_LATTICE_TRIANGULAR:
        return "triangular";
    case NF_LATTICE_SQUARE:
        return "square";
    case NF_LATTICE_HEXAGONAL:
        return "hexagonal";
    case NF_LATTICE_SIMPLE_CUBIC:
        return "simple_cubic";
    case NF_LATTICE_BCC:
        return "bcc";
    case NF_LATTICE_DIAMOND:
        return "diamond";
    }
    return "unknown";
}

int nf_lattice_by_name(const char *name) {
    for (int k = NF_LATTICE_TRIANGULAR; k <= NF_LATTICE_DIAMOND; k++)
        if (!strcmp(name, nf_lattice_name((nf_lattice_kind)k))) return k;
    return -1;
}

int nf_lattice_n_loop(nf_lattice_kind kind) {
    switch (kind) {
    case NF_LATTICE_TRIANGULAR:
        return 3;
    case NF_LATTICE_SQUARE:
        return 4;
    case NF_LATTICE_HEXAGONAL:
        return 6;
    case NF_LATTICE_SIMPLE_CUBIC:
    case NF_LATTICE_BCC:
        return 4;
    case NF_LATTICE_DIAMOND:
        return 6;
    }
    return 0;
}

int nf_lattice_dim(nf_lattice_kind kind) {
    switch (kind) {
    case NF_LATTICE_TRIANGULAR:
    case NF_LATTICE_SQUARE:
    case NF_LATTICE_HEXAGONAL:
        return 2;
    case NF_LATTICE_SIMPLE_CUBIC:
    case NF_LATTICE_BCC:
    case NF_LATTICE_DIAMOND:
        return 3;
    }
    return 0;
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

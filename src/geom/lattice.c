/* lattice.c - a lattice's cell and the strands crossing its crack plane
 * per unit length or area, M, at any orientation (lattice.h; methods.md
 * §2, §7): 2D cells here, 3D ones from the crystal frames of lattice3d.c.
 *
 * Cells (angle 0, L0 = 1; nf_lattice_cell_get):
 *   triangular: a1 = (1, 0), a2 = (1/2, sqrt3/2), one atom; bonds a1, a2, a2-a1.
 *   square:     a1 = (1, 0), a2 = (0, 1), one atom; bonds a1, a2.
 *   hexagonal:  a1 = (sqrt3, 0), a2 = (sqrt3/2, 3/2), atoms A = (0,0), B = (0,1);
 *               bonds from A: (0, 1) (vertical), (+-sqrt3/2, -1/2).
 */
#include "netfrac/lattice.h"

#include <math.h>
#include <string.h>

#include "geom/builders.h"
#include "netfrac/status.h"

#define SQRT3 1.7320508075688772935

double nf_lattice_reduce_angle(double angle) {
    return fmod(angle, 360.0);
}

void nf_lattice_rotate(double c, double s, const double v[2], double out[2]) {
    double x = c * v[0] - s * v[1], y = s * v[0] + c * v[1];
    out[0] = x;
    out[1] = y;
}

void nf_lattice_cell_get(nf_lattice_kind kind, double L0, double angle,
                         nf_lattice_cell *cell) {
    memset(cell, 0, sizeof *cell);
    if (nf_lattice_dim(kind) == 3) {
        nf_lattice_params p = {.kind = kind, .L0 = L0, .angle = angle};
        double R[3][3], period;
        if (nf_lattice3d_frame(&p, R, &period) == NF_OK)
            nf_lattice3d_cell(kind, L0, R, cell);
        return;
    }
    cell->dim = 2;
    double a1[2], a2[2], basis[2][2] = {{0, 0}, {0, 0}};
    static const int tri_di[3] = {1, 0, -1}, tri_dj[3] = {0, 1, 1};
    static const int hex_di[3] = {0, 1, 0}, hex_dj[3] = {0, -1, -1};
    switch (kind) {
    case NF_LATTICE_TRIANGULAR:
        a1[0] = L0, a1[1] = 0;
        a2[0] = 0.5 * L0, a2[1] = 0.5 * SQRT3 * L0;
        cell->n_basis = 1;
        cell->n_bonds = 3;
        for (int b = 0; b < 3; b++) {
            cell->bond_di[b] = tri_di[b];
            cell->bond_dj[b] = tri_dj[b];
        }
        break;
    case NF_LATTICE_SQUARE:
        a1[0] = L0, a1[1] = 0;
        a2[0] = 0, a2[1] = L0;
        cell->n_basis = 1;
        cell->n_bonds = 2;
        cell->bond_di[0] = 1, cell->bond_dj[0] = 0;
        cell->bond_di[1] = 0, cell->bond_dj[1] = 1;
        break;
    case NF_LATTICE_HEXAGONAL:
        a1[0] = SQRT3 * L0, a1[1] = 0;
        a2[0] = 0.5 * SQRT3 * L0, a2[1] = 1.5 * L0;
        basis[1][1] = L0;
        cell->n_basis = 2;
        cell->n_bonds = 3;
        for (int b = 0; b < 3; b++) {
            cell->bond_from[b] = 0;
            cell->bond_to[b] = 1;
            cell->bond_di[b] = hex_di[b];
            cell->bond_dj[b] = hex_dj[b];
        }
        break;
    default:
        cell->dim = 0;
        return;
    }
    double th = nf_lattice_reduce_angle(angle) * (M_PI / 180.0);
    double c = cos(th), s = sin(th);
    nf_lattice_rotate(c, s, a1, cell->a1);
    nf_lattice_rotate(c, s, a2, cell->a2);
    for (int k = 0; k < cell->n_basis; k++)
        nf_lattice_rotate(c, s, basis[k], cell->basis[k]);
    for (int b = 0; b < cell->n_bonds; b++) {
        int f = cell->bond_from[b], t = cell->bond_to[b];
        for (int d = 0; d < 2; d++) /* d = B_t + di a1 + dj a2 - B_f */
            cell->d[b][d] = cell->basis[t][d] + cell->bond_di[b] * cell->a1[d] +
                            cell->bond_dj[b] * cell->a2[d] - cell->basis[f][d];
    }
    cell->area = fabs(cell->a1[0] * cell->a2[1] - cell->a1[1] * cell->a2[0]);
}

double nf_lattice_M(nf_lattice_kind kind, double L0, double angle) {
    if (nf_lattice_reduce_angle(angle) == 0.0) {
        switch (kind) {
        case NF_LATTICE_TRIANGULAR:
            return 2.0 / L0;
        case NF_LATTICE_SQUARE:
            return 1.0 / L0;
        case NF_LATTICE_HEXAGONAL:
            return 1.0 / (SQRT3 * L0);
        case NF_LATTICE_SIMPLE_CUBIC:
            return 1.0 / (L0 * L0);
        case NF_LATTICE_BCC:
            return 3.0 / (L0 * L0);
        case NF_LATTICE_DIAMOND:
            return 0.75 / (L0 * L0);
        }
        return NAN;
    }
    nf_lattice_cell cell;
    nf_lattice_cell_get(kind, L0, angle, &cell);
    if (cell.n_basis == 0) return NAN;
    double sum = 0.0;
    for (int b = 0; b < cell.n_bonds; b++)
        sum += fabs(cell.d[b][1]);
    return sum / cell.area; /* sum_b |b . e_y| / A_cell */
}

double nf_lattice_z_period(const nf_lattice_params *p) {
    double R[3][3], period;
    if (nf_lattice_dim(p->kind) != 3 || nf_lattice3d_frame(p, R, &period) < 0) return NAN;
    return period;
}

int nf_lattice_cell_of(const nf_lattice_params *p, nf_lattice_cell *cell) {
    memset(cell, 0, sizeof *cell);
    NF_TRY(nf_lattice_check_orientation(p));
    if (nf_lattice_dim(p->kind) != 3) {
        nf_lattice_cell_get(p->kind, p->L0, p->angle, cell);
        return NF_OK;
    }
    double R[3][3], period;
    NF_TRY(nf_lattice3d_frame(p, R, &period));
    nf_lattice3d_cell(p->kind, p->L0, R, cell);
    return NF_OK;
}

double nf_lattice_M_of(const nf_lattice_params *p) {
    if (nf_lattice_about_z(p)) return nf_lattice_M(p->kind, p->L0, p->angle);
    double y_crack, M;
    if (nf_lattice_check_orientation(p) < 0 || nf_lattice3d_tilted_crack(p, &y_crack, &M) < 0)
        return NAN;
    return M;
}

double nf_lattice_M_counted(const nf_network *net) {
    double n = 0; /* a coarse strand of weight w stands for w fine ones in parallel */
    for (int64_t s = 0; s < net->n_strands; s++)
        if (net->crossing[s]) n += net->weight[s];
    return n / nf_network_section(net);
}

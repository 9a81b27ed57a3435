/* predict.c - Gamma0 by the scaling law and by Lake-Thomas, and the one table
 * of alpha measured by netfrac (predict.h; methods.md §8).
 *
 * Provenance of the table. Triangular and square: coarse-grained samples of
 * 4,000 layers (the SPEC §5 reference size), `python3 bench/coarse_study.py
 * converge`, doc/benchmarks.md §4; spread = max - min of alpha over 400,
 * 800, 1,600 and 4,000 layers. Hexagonal: coarse-grained samples of 400
 * layers (K2/K1 = 1e4: 200, the largest run), the same command with
 * --lattices hexagonal, doc/benchmarks.md §4; spread = max - min over
 * 160, 200, 400 layers (1e4: 100, 160, 200; not size-converged). Simple cubic
 * (periodic z): the square rows, by the exact equivalence of methods.md §7
 * (test_puretest.c checks it). bcc (periodic z): the coarse-grained slab at
 * 2,048 layers, `python3 bench/coarse_study.py converge --lattices bcc`,
 * doc/benchmarks.md §6.3; spread = max - min over 512, 1,024, 2,048 layers
 * (K2/K1 = 1e4 is not converged). The K2/K1 = 1e4 rows of the triangular
 * and square lattices (and so of simple cubic) were remeasured with larger
 * layouts than the base one (which was 6 % low and 4 % high at 1,600 / 800
 * layers): triangular with the quadrupled one `auto` takes
 * of session 4 (96 L0, 32 cells) at 16,000 layers, spread over 640-16,000
 * (benchmarks.md §2); square still with the doubled one of session 3 at
 * 1,600 layers, which is 1 % high at 640 layers against the quadrupled one.
 * The honeycomb and bcc 1e4 rows are still the base layout's. Every row:
 * m-FJC, stress-free, L_f/L0 = 6, Lx/L_f = 0.5, angle 0, h_c to 1e-8.
 * Rerun those commands and edit this table (and methods.md §8) together.
 */
#include "netfrac/predict.h"

#include <math.h>

#include "netfrac/status.h"

#define SRC_COARSE                                                                       \
    "doc/benchmarks.md §4: coarse-grained, 4000 layers; spread over 400-4000"
#define SRC_SC "methods.md §7: periodic simple cubic = square lattice; the square rows"
#define SRC_BCC                                                                          \
    "doc/benchmarks.md §6.3: coarse-grained periodic bcc slab, 2048 layers; spread "    \
    "over "                                                                              \
    "512-2048"
#define SRC_K1E4_TRI                                                                     \
    "doc/benchmarks.md §2: coarse-grained, quadrupled layout (96 L0, 32 cells), 16000 " \
    "layers; spread over 640-16000"
#define SRC_K1E4                                                                         \
    "doc/benchmarks.md §2: coarse-grained with the doubled layout (session 3), 1600 "   \
    "layers (the largest finished), spread over 400-1600; not size-converged, and 1 % "  \
    "high at 640 layers against the quadrupled layout"
#define SRC_HEX                                                                          \
    "doc/benchmarks.md §4: coarse-grained, 400 layers (1e4: 200); spread over 160-400 " \
    "(1e4: 100-200)"

static const nf_alpha_row table[] = {
    {NF_LATTICE_TRIANGULAR, 1, 0.82849, 0.00545, 4000, SRC_COARSE},
    {NF_LATTICE_TRIANGULAR, 100, 0.70957, 0.00491, 4000, SRC_COARSE},
    {NF_LATTICE_TRIANGULAR, 1e4, 0.71338, 0.04841, 16000, SRC_K1E4_TRI},
    {NF_LATTICE_SQUARE, 1, 1.04811, 0.00321, 4000, SRC_COARSE},
    {NF_LATTICE_SQUARE, 100, 1.30078, 0.00162, 4000, SRC_COARSE},
    {NF_LATTICE_SQUARE, 1e4, 1.41763, 0.02635, 1600, SRC_K1E4},
    {NF_LATTICE_HEXAGONAL, 1, 1.86924, 0.00660, 400, SRC_HEX},
    {NF_LATTICE_HEXAGONAL, 100, 2.52437, 0.02727, 400, SRC_HEX},
    {NF_LATTICE_HEXAGONAL, 1e4, 2.30154, 0.24736, 200, SRC_HEX},
    /* the periodic simple cubic slab is the square lattice (methods §7) */
    {NF_LATTICE_SIMPLE_CUBIC, 1, 1.04811, 0.00321, 4000, SRC_SC},
    {NF_LATTICE_SIMPLE_CUBIC, 100, 1.30078, 0.00162, 4000, SRC_SC},
    {NF_LATTICE_SIMPLE_CUBIC, 1e4, 1.41763, 0.02635, 1600, SRC_SC},
    {NF_LATTICE_BCC, 1, 1.02207, 0.00506, 2048, SRC_BCC},
    {NF_LATTICE_BCC, 100, 1.25025, 0.01056, 2048, SRC_BCC},
    {NF_LATTICE_BCC, 1e4, 1.38109, 0.13353, 2048, SRC_BCC},
};
#define NROWS ((int)(sizeof table / sizeof table[0]))

const nf_alpha_row *nf_predict_alpha_table(int *n) {
    *n = NROWS;
    return table;
}

const char *nf_predict_basis_name(int basis) {
    return basis == NF_ALPHA_INTERPOLATED ? "interpolated"
           : basis == NF_ALPHA_NEAREST    ? "nearest"
                                          : "range";
}

/* alpha and spread of lattice kind at nonlinearity r (NAN: no K2/K1). */
static int lookup(nf_lattice_kind kind, double r, double *alpha, double *spread,
                  int *basis) {
    int lo = -1, hi = -1;
    for (int i = 0; i < NROWS; i++)
        if (table[i].kind == kind) {
            if (lo < 0) lo = i;
            hi = i;
        }
    if (lo < 0)
        return nf_error(
            NF_EINVAL,
            "network.lattice = %s: predict has no measured alpha for this "
            "lattice (tabulated: triangular, square, hexagonal, simple_cubic, bcc)",
            nf_lattice_name(kind));
    if (isnan(r)) {
        double amin = INFINITY, amax = -INFINITY, smax = 0;
        for (int i = lo; i <= hi; i++) {
            amin = fmin(amin, table[i].alpha), amax = fmax(amax, table[i].alpha);
            smax = fmax(smax, table[i].spread);
        }
        *alpha = 0.5 * (amin + amax);
        *spread = 0.5 * (amax - amin) + smax;
        *basis = NF_ALPHA_RANGE;
        return NF_OK;
    }
    if (r <= table[lo].K2_over_K1 || r >= table[hi].K2_over_K1) {
        int e = r <= table[lo].K2_over_K1 ? lo : hi;
        *alpha = table[e].alpha, *spread = table[e].spread;
        *basis = r == table[e].K2_over_K1 ? NF_ALPHA_INTERPOLATED : NF_ALPHA_NEAREST;
        return NF_OK;
    }
    int i = lo;
    while (table[i + 1].K2_over_K1 < r)
        i++;
    double t = (log10(r) - log10(table[i].K2_over_K1)) /
               (log10(table[i + 1].K2_over_K1) - log10(table[i].K2_over_K1));
    *alpha = (1 - t) * table[i].alpha + t * table[i + 1].alpha;
    *spread = (1 - t) * table[i].spread + t * table[i + 1].spread;
    *basis = NF_ALPHA_INTERPOLATED;
    return NF_OK;
}

int nf_predict_gamma0(nf_lattice_kind kind, double angle, const nf_strand *s, double M,
                      nf_prediction *p) {
    nf_strand_info in;
    nf_strand_get_info(s, &in);
    p->f_f = in.f_f, p->L_f = in.L_f, p->L0 = in.L0, p->U_strand = in.U_strand;
    p->K2_over_K1 = in.law == NF_LAW_MFJC ? in.K2 / in.K1 : NAN;
    NF_TRY(lookup(kind, p->K2_over_K1, &p->alpha, &p->alpha_spread, &p->basis));
    if (!isnan(M) && !(M > 0 && isfinite(M)))
        return nf_error(NF_EINVAL,
                        "--M = %g: must be a positive number of strands per "
                        "unit length of the crack plane",
                        M);
    p->M_given = !isnan(M);
    p->M = p->M_given ? M : nf_lattice_M(kind, in.L0, angle);
    double scale = p->M * p->f_f * p->L_f; /* Gamma0 = alpha M f_f L_f */
    p->gamma0 = p->alpha * scale;
    p->gamma0_lo = (p->alpha - p->alpha_spread) * scale;
    p->gamma0_hi = (p->alpha + p->alpha_spread) * scale;
    p->gamma0_LT = p->M * p->U_strand; /* Lake-Thomas */
    p->ratio_to_LT = p->gamma0 / p->gamma0_LT;
    return NF_OK;
}

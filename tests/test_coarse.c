/* test_coarse.c - coarse-grained samples: the all-fine tree is the full
 * lattice; the patch test (affine energy exact, affine state in
 * equilibrium; the honeycomb's with its relaxed sublattice shift); every
 * node inside a coarse edge is tied (2:1 balance);
 * coarse vs full h_c and gamma0; bad layouts rejected. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "netfrac/assembly.h"
#include "netfrac/coarse.h"
#include "netfrac/config.h"
#include "netfrac/lattice.h"
#include "netfrac/newton.h"
#include "netfrac/puretest.h"
#include "netfrac/status.h"

#include "support.h"

#define PATCH_TOL     1e-11 /* affine energy: the same sum in another order */
#define HC_TOL        5e-3  /* issue #3: coarse vs full h_c within 0.5% */
#define GAMMA_TOL     1e-2  /* ... and gamma0 within 1% */
#define HEX_FORCE_TOL 1e-10 /* net corner force / f_f: star centres relaxed to 1e-12 */

static nf_strand *law_for(nf_case *c) {
    nf_strand_params sp;
    nf_strand *s = NULL;
    assert_int_equal(nf_case_strand_params(c, &sp), NF_OK);
    assert_int_equal(nf_strand_create(&sp, &s), NF_OK);
    nf_strand_info in;
    nf_strand_get_info(s, &in);
    c->lattice.L0 = in.L0;
    return s;
}

static nf_network *build(const nf_case *c, double notch, int64_t max_level) {
    nf_lattice_params lp = c->lattice;
    lp.notch = notch;
    nf_coarse_params cp = c->coarse;
    cp.max_level = max_level;
    cp.tip_fraction = c->lattice.notch;
    nf_network *net = NULL;
    int rc = nf_coarse_build(&lp, &cp, &net);
    if (rc != NF_OK) fail_msg("%s", nf_error_message());
    return net;
}

/* Energy (and max free gradient) of the affine pure-shear state. */
static double affine_energy(const nf_network *net, const nf_strand *law, double lambda,
                            double *gmax) {
    nf_system *sys = NULL;
    assert_int_equal(nf_system_create(net, law, 1, &sys), NF_OK);
    double *x = malloc(sizeof(double) * sys->n_full);
    for (int64_t k = 0; k < sys->n_full; k++)
        x[k] = net->X[k] * (k % net->dim == 1 ? lambda : 1.0);
    double U;
    nf_system_eval(sys, x, NF_EVAL_ENERGY | NF_EVAL_GRADIENT, &U);
    *gmax = 0;
    for (int64_t k = 0; k < sys->n_free; k++)
        *gmax = fmax(*gmax, fabs(sys->g[sys->free_coord[k]]));
    free(x);
    nf_system_destroy(&sys);
    return U;
}

/* Energy of the honeycomb's homogeneous state at stretch lambda with its
 * cell corners (the B atoms, rows y = 1.5 J L0) held at their affine places
 * and the star centres relaxed (the unit cell's internal shift). The corners
 * are clamped in a copy whose reference positions are the affine ones (a
 * strand's rest length is m L0, not its drawn length). *fmax: the largest
 * net force on a corner at least `margin` from the sample boundary (*fnet): 0 when
 * the relaxed homogeneous state is an equilibrium, as in the full lattice. */
static double cell_state_energy(const nf_network *net, const nf_strand *law,
                                double lambda, double margin, double *fnet) {
    nf_network *cp = NULL;
    assert_int_equal(nf_network_copy(net, &cp), NF_OK);
    uint8_t *corner = calloc((size_t)cp->n_nodes, 1);
    for (int64_t i = 0; i < cp->n_nodes; i++) {
        double r = cp->X[2 * i + 1] / (1.5 * cp->L0);
        corner[i] = fabs(r - (double)llround(r)) < 1e-9;
        cp->X[2 * i + 1] *= lambda;
        if (corner[i] && cp->master[2 * i] < 0)
            cp->role[i] = NF_NODE_BOTTOM;
        else if (!corner[i])
            cp->role[i] = 0;
    }
    nf_system *sys = NULL;
    nf_newton *nw = NULL;
    assert_int_equal(nf_system_create(cp, law, 1, &sys), NF_OK);
    assert_int_equal(nf_newton_create(sys, &nw), NF_OK);
    double *x = malloc(sizeof(double) * sys->n_full);
    memcpy(x, cp->X, sizeof(double) * sys->n_full);
    nf_system_apply_grip(sys, cp->h0, x);
    nf_newton_params np = {1e-12 * cp->L0, 1e-12, 100, 5, 1e-3 * cp->L0, 0.1 * cp->L0};
    nf_solver_stats stats = {0};
    nf_newton_report rep;
    assert_int_equal(nf_newton_solve(nw, x, &np, &stats, &rep), NF_OK);
    assert_int_equal(rep.reason, NF_NEWTON_CONVERGED);
    double U;
    nf_system_eval(sys, x, NF_EVAL_ENERGY | NF_EVAL_GRADIENT, &U);
    *fnet = 0;
    const double d = margin * cp->L0;
    for (int64_t i = 0; i < cp->n_nodes; i++) {
        const double *p = net->X + 2 * i;
        if (!corner[i] || cp->master[2 * i] >= 0 || p[0] < d || p[0] > cp->w0 - d ||
            p[1] < d || p[1] > cp->h0 - d)
            continue;
        *fnet = fmax(*fnet, hypot(sys->g[2 * i], sys->g[2 * i + 1]));
    }
    free(x), free(corner);
    nf_newton_destroy(&nw);
    nf_system_destroy(&sys);
    nf_network_destroy(&cp);
    return U;
}

/* coarse is coarse-grained against fine: fewer nodes (by more than the
 * factor fewer), hanging nodes, strands up to at least level min_level.
 * Returns its highest level. */
static int64_t assert_coarsened(const nf_network *coarse, const nf_network *fine,
                                int64_t fewer, int64_t min_level) {
    int64_t hanging = 0, maxlevel = 0;
    for (int64_t i = 0; i < coarse->n_nodes; i++)
        hanging += coarse->master[2 * i] >= 0;
    for (int64_t s = 0; s < coarse->n_strands; s++)
        if (coarse->level[s] > maxlevel) maxlevel = coarse->level[s];
    assert_true(coarse->n_nodes < fine->n_nodes / fewer);
    assert_true(hanging > 0 && maxlevel >= min_level);
    return maxlevel;
}

/* The honeycomb's patch test: its relaxed homogeneous state (corners affine,
 * star centres shifted) has the same energy coarse and fine, and is an
 * equilibrium of the coarse network too: no net force on any corner, at
 * transitions and hanging nodes included (methods.md §5). */
static void test_patch_hexagonal(void **st) {
    (void)st;
    nf_case c;
    kind_case(&c, NF_LATTICE_HEXAGONAL, 128);
    c.coarse.fine_radius = 8;
    assert_int_equal(nf_case_set(&c, "network.coarse_level_width=4"), NF_OK);
    nf_strand *law = law_for(&c);
    nf_network *coarse = build(&c, 0.0, 12), *fine = build(&c, 0.0, 0);
    int64_t maxlevel = assert_coarsened(coarse, fine, 4, 3);
    const double lambdas[2] = {1.3, 2.5};
    for (int k = 0; k < 2; k++) {
        double fc, ff;
        double Uc = cell_state_energy(coarse, law, lambdas[k], 3, &fc),
               Uf = cell_state_energy(fine, law, lambdas[k], 3, &ff);
        print_message("hexagonal, lambda %.1f: %lld nodes (full %lld), levels 0..%lld: U "
                      "%.15g vs %.15g (%+.1e), corner force %.1e vs %.1e\n",
                      lambdas[k], (long long)coarse->n_nodes, (long long)fine->n_nodes,
                      (long long)maxlevel, Uc, Uf, Uc / Uf - 1, fc, ff);
        assert_true(fabs(Uc - Uf) <= PATCH_TOL * Uf);
        assert_true(fc <= HEX_FORCE_TOL && ff <= HEX_FORCE_TOL);
    }
    nf_network_destroy(&coarse);
    nf_network_destroy(&fine);
    nf_strand_destroy(&law);
}

/* Level of the strand whose reference midpoint is nearest (x, y). */
static int level_near(const nf_network *net, double x, double y) {
    double best = INFINITY;
    int lev = -1;
    for (int64_t s = 0; s < net->n_strands; s++) {
        const double *a = net->X + 2 * net->ends[2 * s],
                     *b = net->X + 2 * net->ends[2 * s + 1];
        double d = hypot(0.5 * (a[0] + b[0]) - x, 0.5 * (a[1] + b[1]) - y);
        if (d < best) best = d, lev = net->level[s];
    }
    return lev;
}

/* Bands along the tip's rays (methods.md §5): on the bond direction from the
 * tip that leans back over the crack (triangular 120 degrees, square 90) the
 * cells are finer than without bands and than at the mirror point ahead
 * (60 degrees; for the square the point as far ahead along x), which the
 * tip's box alone treats alike; a banded layout adds nodes and keeps the
 * patch test (affine energy exact, the affine state an equilibrium); a band
 * with one factor 0, or on the honeycomb, is refused. */
static void test_bands(void **st) {
    (void)st;
    const nf_lattice_kind kinds[2] = {NF_LATTICE_TRIANGULAR, NF_LATTICE_SQUARE};
    const double across[2] = {NF_COARSE_BAND_ACROSS_TRI, NF_COARSE_BAND_ACROSS_SQUARE};
    for (int k = 0; k < 2; k++) {
        nf_case c;
        kind_case(&c, kinds[k], 192);
        c.coarse.fine_radius = 8, c.coarse.level_width = 4;
        nf_strand *law = law_for(&c);
        nf_network *plain = build(&c, c.lattice.notch, 12);
        c.coarse.band_along = NF_COARSE_BAND_ALONG, c.coarse.band_across = across[k];
        nf_network *band = build(&c, c.lattice.notch, 12);
        assert_true(band->n_nodes > plain->n_nodes);
        /* the tip: the crack plane at the notch; points 48 L0 away */
        const double L0 = c.lattice.L0, tx = c.lattice.notch * band->w0,
                     ty = band->y_crack;
        const double D = 48 * L0, ax = k == 0 ? -0.5 : 0.0,
                     ay = k == 0 ? 0.5 * sqrt(3) : 1.0;
        const double bx = k == 0 ? 0.5 : 1.0, by = k == 0 ? 0.5 * sqrt(3) : 0.0;
        int on = level_near(band, tx + D * ax, ty + D * ay),
            off = level_near(band, tx + D * bx, ty + D * by),
            on_plain = level_near(plain, tx + D * ax, ty + D * ay),
            below = level_near(band, tx + D * ax, ty - D * ay);
        print_message("%s bands: %lld nodes (without %lld); level on the ray %d (without "
                      "%d), mirror ray %d, ahead %d\n",
                      nf_lattice_name(kinds[k]), (long long)band->n_nodes,
                      (long long)plain->n_nodes, on, on_plain, below, off);
        assert_true(on < on_plain && on < off && below == on);
        nf_network *coarse = build(&c, 0.0, 12), *fine = build(&c, 0.0, 0);
        double gc, gf;
        double Uc = affine_energy(coarse, law, 1.7, &gc),
               Uf = affine_energy(fine, law, 1.7, &gf);
        assert_true(fabs(Uc - Uf) <= PATCH_TOL * Uf);
        assert_true(gc <= 1e-12 * Uf && gf <= 1e-12 * Uf);
        nf_network_destroy(&coarse);
        nf_network_destroy(&fine);
        nf_network_destroy(&plain);
        nf_network_destroy(&band);
        nf_strand_destroy(&law);
    }
    nf_case c;
    nf_case_default(&c);
    c.lattice.L0 = 1;
    c.lattice.layers = 64;
    nf_coarse_params cp = c.coarse;
    nf_network *net = NULL;
    cp.band_along = 8, cp.band_across = 0;
    assert_int_equal(nf_coarse_build(&c.lattice, &cp, &net), NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), "network.coarse_band_across"));
    c.lattice.kind = NF_LATTICE_HEXAGONAL;
    cp.band_across = 0.25;
    assert_int_equal(nf_coarse_build(&c.lattice, &cp, &net), NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), "network.coarse_band_along"));
    assert_null(net);
}

static void test_all_fine_is_full(void **st) {
    (void)st;
    const nf_lattice_kind kinds[3] = {NF_LATTICE_TRIANGULAR, NF_LATTICE_SQUARE,
                                      NF_LATTICE_HEXAGONAL};
    for (int k = 0; k < 3; k++) {
        nf_case c;
        kind_case(&c, kinds[k],
                  12 + (k == 2)); /* the honeycomb: both crack-plane parities */
        nf_strand *law = law_for(&c);
        nf_network *tree = build(&c, c.lattice.notch, 0), *full = NULL;
        assert_int_equal(nf_lattice_build(&c.lattice, &full), NF_OK);
        assert_int_equal(tree->n_nodes, full->n_nodes);
        assert_int_equal(tree->n_strands, full->n_strands);
        assert_int_equal(tree->n_notched, full->n_notched);
        double g1, g2;
        double U1 = affine_energy(tree, law, 1.3, &g1),
               U2 = affine_energy(full, law, 1.3, &g2);
        assert_true(fabs(U1 - U2) <= PATCH_TOL * U2);
        int roles_t[16] = {0}, roles_f[16] = {0};
        for (int64_t i = 0; i < tree->n_nodes; i++)
            roles_t[tree->role[i] & 15]++;
        for (int64_t i = 0; i < full->n_nodes; i++)
            roles_f[full->role[i] & 15]++;
        for (int r = 0; r < 16; r++)
            assert_int_equal(roles_t[r], roles_f[r]);
        nf_network_destroy(&tree);
        nf_network_destroy(&full);
        nf_strand_destroy(&law);
    }
}

/* Affine deformation: the coarse network's energy is the full one's, and
 * the affine state is an equilibrium (no spurious forces at transitions). */
static void test_patch(void **st) {
    (void)st;
    const nf_lattice_kind kinds[2] = {NF_LATTICE_TRIANGULAR, NF_LATTICE_SQUARE};
    for (int k = 0; k < 2; k++) {
        nf_case c;
        kind_case(&c, kinds[k], 192);
        nf_strand *law = law_for(&c);
        nf_network *coarse = build(&c, 0.0, 12), *fine = build(&c, 0.0, 0);
        int64_t maxlevel = assert_coarsened(coarse, fine, 4, 3);
        double gc, gf;
        double Uc = affine_energy(coarse, law, 1.7, &gc),
               Uf = affine_energy(fine, law, 1.7, &gf);
        print_message("%s: %lld nodes (full %lld), levels 0..%lld: U %.15g vs %.15g\n",
                      nf_lattice_name(kinds[k]), (long long)coarse->n_nodes,
                      (long long)fine->n_nodes, (long long)maxlevel, Uc, Uf);
        assert_true(fabs(Uc - Uf) <= PATCH_TOL * Uf);
        assert_true(gc <= 1e-12 * Uf && gf <= 1e-12 * Uf);
        /* every node strictly inside a coarse edge is its tied midpoint */
        for (int64_t s = 0; s < coarse->n_strands; s++) {
            int m = 1 << coarse->level[s];
            if (m < 2) continue;
            const double *a = coarse->X + 2 * coarse->ends[2 * s];
            const double *b = coarse->X + 2 * coarse->ends[2 * s + 1];
            for (int64_t i = 0; i < coarse->n_nodes; i++) {
                const double *p = coarse->X + 2 * i;
                double cr = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
                double t =
                    ((p[0] - a[0]) * (b[0] - a[0]) + (p[1] - a[1]) * (b[1] - a[1])) /
                    ((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]));
                if (fabs(cr) > 1e-9 || t <= 1e-9 || t >= 1 - 1e-9) continue;
                assert_true(fabs(t - 0.5) < 1e-9);
                assert_true(coarse->master[2 * i] >= 0);
            }
            if (s > 2000) break; /* the check is O(n^2): a sample of strands */
        }
        nf_network_destroy(&coarse);
        nf_network_destroy(&fine);
        nf_strand_destroy(&law);
    }
}

/* The pure-shear test, coarse vs full, on a small sample with levels. */
static void test_coarse_vs_full(void **st) {
    (void)st;
    /* the honeycomb's full network is slow: 24 layers (levels 0..3) */
    const nf_lattice_kind kinds[3] = {NF_LATTICE_TRIANGULAR, NF_LATTICE_SQUARE,
                                      NF_LATTICE_HEXAGONAL};
    const int64_t layers[3] = {64, 64, 24};
    const double width[3] = {6, 6, 4};
    for (int k = 0; k < 3; k++) {
        nf_case c;
        kind_case(&c, kinds[k], layers[k]);
        c.solver.threads = 1;
        c.coarse.fine_radius = 12;
        char set[64];
        snprintf(set, sizeof set, "network.coarse_level_width=%g", width[k]);
        assert_int_equal(nf_case_set(&c, set), NF_OK);
        nf_strand *law = law_for(&c);
        nf_puretest_result full, coarse;
        assert_int_equal(nf_puretest_run(&c, law, &full, NULL, NULL, NULL, NULL, NULL),
                         NF_OK);
        c.coarse_mode = NF_COARSE_AUTO;
        assert_int_equal(nf_puretest_run(&c, law, &coarse, NULL, NULL, NULL, NULL, NULL),
                         NF_OK);
        assert_int_equal(full.outcome, NF_OUTCOME_RUPTURE);
        assert_int_equal(coarse.outcome, NF_OUTCOME_RUPTURE);
        double dh = coarse.h_c / full.h_c - 1, dg = coarse.gamma0 / full.gamma0 - 1;
        print_message("%s %lld layers: nodes %lld vs %lld, h_c %+.2e, gamma0 %+.2e\n",
                      nf_lattice_name(kinds[k]), (long long)layers[k],
                      (long long)coarse.nodes, (long long)full.nodes, dh, dg);
        assert_true(coarse.nodes < full.nodes);
        assert_true(fabs(dh) < HC_TOL && fabs(dg) < GAMMA_TOL);
        assert_true(coarse.coarse_stretch_max < 0.9);
        /* counted M: coarse crossing strands count with their weight */
        print_message("  M counted %.6g (full %.6g), closed form %.6g\n",
                      coarse.M_counted, full.M_counted, coarse.M);
        /* (a coarse honeycomb star's crossing arms carry the star's weight,
           not the count of fine strands they cross: no check there) */
        if (kinds[k] != NF_LATTICE_HEXAGONAL)
            assert_true(fabs(coarse.M_counted / full.M_counted - 1.0) < 0.02);
        nf_strand_destroy(&law);
    }
}

static void test_bad_layouts(void **st) {
    (void)st;
    nf_case c;
    nf_case_default(&c);
    c.lattice.L0 = 1;
    nf_coarse_params cp = c.coarse;
    nf_network *net = NULL;
    c.lattice.angle = 15;
    assert_int_equal(nf_coarse_build(&c.lattice, &cp, &net), NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), "network.angle"));
    c.lattice.angle = 0;
    cp.fine_radius = 0.5;
    assert_int_equal(nf_coarse_build(&c.lattice, &cp, &net), NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), "network.coarse_fine_radius"));
    assert_null(net);
}

/* The all-fine tree of a 3D kind is the full slab: nodes, strands, notch
 * and affine energy. */
static void fine_tree_is_full(nf_case *c, const nf_strand *law) {
    nf_network *tree = build(c, c->lattice.notch, 0), *full = NULL;
    assert_int_equal(nf_lattice_build(&c->lattice, &full), NF_OK);
    assert_int_equal(tree->n_nodes, full->n_nodes);
    assert_int_equal(tree->n_strands, full->n_strands);
    assert_int_equal(tree->n_notched, full->n_notched);
    double g1, g2, U1 = affine_energy(tree, law, 1.3, &g1),
                   U2 = affine_energy(full, law, 1.3, &g2);
    assert_true(fabs(U1 - U2) <= PATCH_TOL * U2);
    nf_network_destroy(&tree);
    nf_network_destroy(&full);
}

/* The patch test at 96 layers with levels: fewer nodes than the full slab
 * (by more than `fewer`), hanging nodes, levels up to at least min_level,
 * the full slab's affine energy and M; `equilibrium`: the affine state is
 * one (bcc; the diamond's inner atoms relax). */
static void patch_test_96(nf_case *c, const nf_strand *law, const char *name,
                          int64_t fewer, int64_t min_level, int equilibrium) {
    c->lattice.layers = 96;
    c->coarse.fine_radius = 4;
    assert_int_equal(nf_case_set(c, "network.coarse_level_width=2"),
                     NF_OK); /* more levels */
    nf_network *coarse = build(c, 0.0, 12), *fine = build(c, 0.0, 0);
    int64_t maxlevel = assert_coarsened(coarse, fine, fewer, min_level);
    double gc, gf, Uc = affine_energy(coarse, law, 1.7, &gc),
                   Uf = affine_energy(fine, law, 1.7, &gf);
    print_message("%s slab: %lld nodes (full %lld), levels 0..%lld: U %.15g vs %.15g\n",
                  name, (long long)coarse->n_nodes, (long long)fine->n_nodes,
                  (long long)maxlevel, Uc, Uf);
    assert_true(fabs(Uc - Uf) <= PATCH_TOL * Uf);
    if (equilibrium) assert_true(gc <= 1e-12 * Uf && gf <= 1e-12 * Uf);
    assert_true(fabs(nf_lattice_M_counted(coarse) / nf_lattice_M_counted(fine) - 1) <
                1e-12);
    nf_network_destroy(&coarse);
    nf_network_destroy(&fine);
}

/* The pure-shear test of c, coarse (rc) and full (rf): both rupture, the
 * coarse one with fewer nodes, h_c and gamma0 within HC_TOL, GAMMA_TOL. */
static void coarse_follows_full(nf_case *c, const nf_strand *law, const char *name,
                                nf_puretest_result *rc, nf_puretest_result *rf) {
    c->solver.threads = 1;
    c->coarse_mode = NF_COARSE_OFF;
    assert_int_equal(nf_puretest_run(c, law, rf, NULL, NULL, NULL, NULL, NULL), NF_OK);
    c->coarse_mode = NF_COARSE_AUTO;
    assert_int_equal(nf_puretest_run(c, law, rc, NULL, NULL, NULL, NULL, NULL), NF_OK);
    if (rf->outcome != NF_OUTCOME_RUPTURE) fail_msg("full: %s", rf->message);
    if (rc->outcome != NF_OUTCOME_RUPTURE) fail_msg("coarse: %s", rc->message);
    print_message("%s %lld layers: h_c/h0 %.8g (coarse, %lld nodes) vs %.8g (full, "
                  "%lld); gamma0 %.8g vs %.8g\n",
                  name, (long long)c->lattice.layers, rc->h_c_over_h0,
                  (long long)rc->nodes, rf->h_c_over_h0, (long long)rf->nodes, rc->gamma0,
                  rf->gamma0);
    assert_true(rc->nodes < rf->nodes);
    assert_true(fabs(rc->h_c / rf->h_c - 1) < HC_TOL);
    assert_true(fabs(rc->gamma0 / rf->gamma0 - 1) < GAMMA_TOL);
}

/* 3D (coarse3d.c): the periodic one-cell slab. The all-fine bcc tree is the
 * full bcc slab (nodes, strands, notch, affine energy); with levels, the
 * patch test holds (affine energy of the full slab, affine state in
 * equilibrium) and h_c and gamma0 follow the full network; simple cubic's
 * is the lifted square network; free faces and thick slabs are refused with
 * a message naming the key. */
static void test_coarse_3d(void **st) {
    (void)st;
    nf_case c;
    kind_case(&c, NF_LATTICE_BCC, 12);
    c.lattice.thickness = 1;
    nf_strand *law = law_for(&c);
    fine_tree_is_full(&c, law);
    patch_test_96(&c, law, "bcc", 4, 3, 1);
    /* the pure-shear test, coarse vs full, 32 layers (a fine box of 8 L0: at
       4 L0, with the crack faces fine, h_c is 0.28 % low and gamma0 1.7 %) */
    c.lattice.layers = 32;
    c.coarse.fine_radius = 8;
    nf_puretest_result rf, rc;
    coarse_follows_full(&c, law, "bcc", &rc, &rf);
    nf_strand_destroy(&law);
    /* refusals */
    const struct {
        nf_lattice_kind kind;
        int64_t thickness;
        int z_faces;
        const char *key;
    } bad[] = {{NF_LATTICE_DIAMOND, 2, NF_Z_PERIODIC, "network.thickness"},
               {NF_LATTICE_BCC, 1, NF_Z_FREE, "network.z_faces"},
               {NF_LATTICE_SIMPLE_CUBIC, 2, NF_Z_PERIODIC, "network.thickness"}};
    for (int k = 0; k < 3; k++) {
        nf_lattice_params lp = c.lattice;
        lp.kind = bad[k].kind, lp.thickness = bad[k].thickness,
        lp.z_faces = bad[k].z_faces;
        nf_network *net = NULL;
        assert_int_equal(nf_coarse_build(&lp, &c.coarse, &net), NF_EINVAL);
        assert_null(net);
        assert_non_null(strstr(nf_error_message(), bad[k].key));
    }
    nf_lattice_params lp = c.lattice; /* a tilt */
    lp.plane[0] = 1, lp.plane[1] = 1, lp.plane[2] = 0;
    nf_network *net = NULL;
    assert_int_equal(nf_coarse_build(&lp, &c.coarse, &net), NF_EINVAL);
    assert_null(net);
    assert_non_null(strstr(nf_error_message(), "network.crack_plane = '1 1 0'"));
}

/* Diamond (coarse3d.c): the all-fine tree is the full one-cell slab (nodes,
 * strands, notch, affine energy); with levels the affine energy is the full
 * slab's (every coarse leaf is a fine cell scaled by m, weight m; the
 * diamond's affine state is not an equilibrium, its inner atoms relax); and
 * the pure-shear test follows the full network (24 layers, K2/K1 = 100,
 * fine box 6 L0, Newton allowed 1000 iterations: measured h_c -4.2e-5,
 * alpha -3.6e-4, 491 against 613 nodes). */
static void test_coarse_diamond(void **st) {
    (void)st;
    nf_case c;
    kind_case(&c, NF_LATTICE_DIAMOND, 13); /* not a whole number of cubic cells */
    c.lattice.thickness = 1;
    nf_strand *law = law_for(&c);
    fine_tree_is_full(&c, law);
    patch_test_96(&c, law, "diamond", 2, 2, 0);
    c.lattice.layers = 24;
    c.coarse.fine_radius = 6;
    /* the default 100 Newton iterations per load step: before Newton's
       attainable-accuracy test (methods §4) the floppy coarse slab stopped at
       h/h0 = 1.34 with them and needed 1000 */
    nf_puretest_result rf, rc;
    coarse_follows_full(&c, law, "diamond", &rc, &rf);
    /* the floppy coarse slab finishes through the attainable-accuracy test */
    print_message("attainable-accuracy stops: coarse %lld, full %lld\n",
                  (long long)rc.notched_stats.attained,
                  (long long)rf.notched_stats.attained);
    assert_true(rc.notched_stats.attained > 0);
    nf_strand_destroy(&law);
}

/* The layout auto takes: the base layout (fine radius 24 L0, 8 cells per
 * level, no bands), and for a strand stiffening more than 100-fold from L0
 * to L_f (m-FJC K2/K1 = 1e4, not 100; linear never) on the triangular and
 * square lattices the base box with bands along the tip's rays (the
 * honeycomb doubles the width only, bcc and diamond double the layout,
 * simple cubic quadruples it). The sample built is the chosen one (same
 * nodes and h_c as the banded layout given by hand, more nodes than the
 * base one); what the user gives is kept (a radius or width given: the
 * quadrupled box, no bands); the results say what was used; the INI echo
 * leaves it not given, so a rerun from case.ini chooses again. */
static void test_auto_layout(void **st) {
    (void)st;
    const double K[3] = {1.0, 100.0, 1e4};
    const int want[3] = {0, 0, 1};
    for (int k = 0; k < 3; k++) {
        nf_case c;
        nf_case_default(&c);
        c.strand.nonlinearity = K[k];
        nf_strand *law = law_for(&c);
        assert_int_equal(nf_coarse_stiffening(law), want[k]);
        nf_strand_destroy(&law);
    }
    nf_case c;
    nf_case_default(&c);
    assert_int_equal(nf_case_set(&c, "strand.law=linear"), NF_OK);
    nf_strand *law = law_for(&c);
    assert_int_equal(nf_coarse_stiffening(law), 0);
    nf_strand_destroy(&law);
    nf_case_default(&c);
    c.strand.nonlinearity = 1e4;
    law = law_for(&c);
    nf_coarse_params lay = c.coarse;                        /* not chosen: NAN */
    nf_coarse_auto_layout(NF_LATTICE_HEXAGONAL, law, &lay); /* width only */
    assert_true(lay.fine_radius == 24 && lay.level_width == 16);
    lay = c.coarse;
    nf_coarse_auto_layout(NF_LATTICE_BCC, law, &lay); /* bcc, diamond: doubled */
    assert_true(lay.fine_radius == 48 && lay.level_width == 16);
    lay = c.coarse;
    nf_coarse_auto_layout(NF_LATTICE_SIMPLE_CUBIC, law, &lay); /* the square slab */
    assert_true(lay.fine_radius == 96 && lay.level_width == 32 && lay.band_along == 0);
    lay = c.coarse;
    nf_coarse_auto_layout(NF_LATTICE_SQUARE, law, &lay); /* 2D: the base box, bands */
    assert_true(lay.fine_radius == 24 && lay.level_width == 8);
    assert_true(lay.band_along == NF_COARSE_BAND_ALONG &&
                lay.band_across == NF_COARSE_BAND_ACROSS_SQUARE);
    lay = c.coarse;
    nf_coarse_auto_layout(NF_LATTICE_TRIANGULAR, law, &lay);
    assert_true(lay.fine_radius == 24 && lay.level_width == 8);
    assert_true(lay.band_along == NF_COARSE_BAND_ALONG &&
                lay.band_across == NF_COARSE_BAND_ACROSS_TRI);
    lay = c.coarse;
    lay.level_width = 12; /* a width the user gave is kept: quadrupled box, no bands */
    nf_coarse_auto_layout(NF_LATTICE_SQUARE, law, &lay);
    assert_true(lay.fine_radius == 96 && lay.level_width == 12);
    assert_true(lay.band_along == 0 && lay.band_across == 0);
    for (int k = 0; k < 2; k++) { /* one band key given as 0: no bands, quadrupled box */
        lay = c.coarse;
        if (k == 0)
            lay.band_along = 0;
        else
            lay.band_across = 0;
        nf_coarse_auto_layout(NF_LATTICE_TRIANGULAR, law, &lay);
        assert_true(lay.fine_radius == 96 && lay.level_width == 32);
        assert_true(lay.band_along == 0 && lay.band_across == 0);
    }
    nf_strand_destroy(&law);
    /* K2/K1 <= 100: the base layout without bands, as before bands existed */
    nf_case_default(&c);
    law = law_for(&c);
    const nf_lattice_kind two_d[3] = {NF_LATTICE_TRIANGULAR, NF_LATTICE_SQUARE,
                                      NF_LATTICE_HEXAGONAL};
    for (int k = 0; k < 3; k++) {
        lay = c.coarse;
        nf_coarse_auto_layout(two_d[k], law, &lay);
        assert_true(lay.fine_radius == 24 && lay.level_width == 8);
        assert_true(lay.band_along == 0 && lay.band_across == 0);
    }
    nf_strand_destroy(&law);
    nf_case_default(&c);
    c.strand.nonlinearity = 1e4;
    /* auto's choice reaches the run and equals the same layout given; the
       bands add nodes to the base box at 100 layers */
    c.lattice.layers = 100;
    c.solver.threads = 1;
    c.coarse_mode = NF_COARSE_AUTO;
    law = law_for(&c);
    nf_puretest_result r, r2, r1;
    assert_true(isnan(c.coarse.level_width) && isnan(c.coarse.fine_radius));
    assert_int_equal(nf_puretest_run(&c, law, &r, NULL, NULL, NULL, NULL, NULL), NF_OK);
    assert_true(r.coarse_level_width == 8 && r.coarse_fine_radius == 24);
    assert_true(r.coarse_band_along == NF_COARSE_BAND_ALONG &&
                r.coarse_band_across == NF_COARSE_BAND_ACROSS_TRI);
    nf_case given = c;
    assert_int_equal(nf_case_set(&given, "network.coarse_level_width=8"), NF_OK);
    assert_int_equal(nf_case_set(&given, "network.coarse_fine_radius=24"), NF_OK);
    assert_int_equal(nf_case_set(&given, "network.coarse_band_along=8"), NF_OK);
    assert_int_equal(nf_case_set(&given, "network.coarse_band_across=0.25"), NF_OK);
    assert_int_equal(nf_puretest_run(&given, law, &r2, NULL, NULL, NULL, NULL, NULL),
                     NF_OK);
    assert_int_equal(nf_case_set(&given, "network.coarse_band_along=0"), NF_OK);
    assert_int_equal(nf_case_set(&given, "network.coarse_band_across=0"), NF_OK);
    assert_int_equal(nf_puretest_run(&given, law, &r1, NULL, NULL, NULL, NULL, NULL),
                     NF_OK);
    assert_true(r1.coarse_level_width == 8 && r1.coarse_fine_radius == 24);
    assert_true(r1.coarse_band_along == 0);
    assert_int_equal(r.nodes, r2.nodes);
    assert_true(r.h_c == r2.h_c);
    assert_true(r1.nodes < r2.nodes);
    char *text = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&text, &len);
    assert_int_equal(nf_case_write_ini(&c, fp), NF_OK);
    fclose(fp);
    assert_non_null(strstr(text, "; coarse_level_width = (not given"));
    assert_non_null(strstr(text, "; coarse_fine_radius = (not given"));
    free(text);
    nf_strand_destroy(&law);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_all_fine_is_full),
        cmocka_unit_test(test_patch),
        cmocka_unit_test(test_patch_hexagonal),
        cmocka_unit_test(test_coarse_vs_full),
        cmocka_unit_test(test_bad_layouts),
        cmocka_unit_test(test_coarse_3d),
        cmocka_unit_test(test_coarse_diamond),
        cmocka_unit_test(test_auto_layout),
        cmocka_unit_test(test_bands),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

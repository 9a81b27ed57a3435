/* figures.c - the standard figures of netfrac (figures.h), composed from
 * plot.h series: what goes on each axis, the colours (lattice k takes
 * palette colour k), the labels and the notes with the fitted numbers. */
#include "netfrac/figures.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "netfrac/plot.h"
#include "netfrac/status.h"

#define CURVE_POINTS 300 /* samples of a strand law */
#define LT_COLOR     6   /* black: the Lake-Thomas points */

/* Palette colour of a lattice: fixed per known lattice, so figures agree. */
static int lattice_color(const char *name, int fallback) {
    if (!strcmp(name, "triangular")) return 0;
    if (!strcmp(name, "square")) return 1;
    if (!strcmp(name, "hexagonal")) return 2;
    return 3 + fallback % 3;
}

int nf_figure_collapse(const nf_fit_data *d, const nf_fit_lattice *lat, int n_lat,
                       const char *path) {
    nf_plot *p = NULL;
    double *x = malloc((size_t)(d->n > 0 ? d->n : 1) * sizeof *x);
    double *y = malloc((size_t)(d->n > 0 ? d->n : 1) * sizeof *y);
    char label[160];
    int rc = NF_OK;
    if (!x || !y) {
        rc = nf_error(NF_ENOMEM, "figure '%s': out of memory", path);
        goto done;
    }
    rc = nf_plot_create("Collapse: Γ#d0#u/M = α f#df#u L#df#u",
                        "f#df#u L#df#u  [force × length]", "Γ#d0#u/M  [force × length]",
                        NF_PLOT_LOG, NF_PLOT_LOG, &p);
    if (rc < 0) goto done;
    double xmin = INFINITY, xmax = -INFINITY;
    for (int64_t i = 0; i < d->n; i++) {
        double v = d->p[i].f_f * d->p[i].L_f;
        xmin = fmin(xmin, v), xmax = fmax(xmax, v);
    }
    /* Lake-Thomas first, so the lattices are drawn over it */
    int64_t m = 0;
    for (int64_t i = 0; i < d->n; i++)
        if (isfinite(d->p[i].U_strand) && d->p[i].U_strand > 0)
            x[m] = d->p[i].f_f * d->p[i].L_f, y[m] = d->p[i].U_strand, m++;
    if (m > 0) {
        rc = nf_plot_series(p, x, y, m, "Lake-Thomas: Γ#d0#u/M = U#dstrand#u",
                            LT_COLOR + 0, NF_PLOT_MARKERS);
        if (rc < 0) goto done;
    }
    for (int j = 0; j < n_lat; j++) {
        const nf_fit_lattice *L = &lat[j];
        int col = lattice_color(L->lattice, j);
        m = 0;
        for (int64_t i = 0; i < d->n; i++)
            if (!strcmp(d->p[i].lattice, L->lattice))
                x[m] = d->p[i].f_f * d->p[i].L_f, y[m] = d->p[i].gamma0_over_M, m++;
        snprintf(label, sizeof label, "%s: α = %.3g (n = %lld)", L->lattice, L->fit.alpha,
                 (long long)L->fit.n);
        if ((rc = nf_plot_series(p, x, y, m, label, col, NF_PLOT_MARKERS)) < 0) goto done;
        if (isfinite(xmin) && xmax >= xmin) {
            double lx[2] = {xmin, xmax},
                   ly[2] = {L->fit.alpha * xmin, L->fit.alpha * xmax};
            if (xmax == xmin)
                lx[0] = 0.5 * xmin, lx[1] = 2 * xmax, ly[0] = L->fit.alpha * lx[0],
                ly[1] = L->fit.alpha * lx[1];
            if ((rc = nf_plot_series(p, lx, ly, 2, NULL, col, NF_PLOT_SOLID)) < 0)
                goto done;
        }
    }
    rc = nf_plot_note(p, 0.45, 0.05, "lines: least-squares fits in log space");
    if (rc >= 0) rc = nf_plot_write(p, path);
done:
    nf_plot_destroy(&p);
    free(x), free(y);
    return rc;
}

int nf_figure_alpha_loop(const nf_fit_lattice *lat, int n_lat, const nf_fit_loop *loop,
                         const char *path) {
    nf_plot *p = NULL;
    char label[160];
    int rc = nf_plot_create("Prefactor α against the smallest loop", "n#dloop#u − 2",
                            "α = Γ#d0#u / (M f#df#u L#df#u)", NF_PLOT_LINEAR,
                            NF_PLOT_LINEAR, &p);
    if (rc < 0) return rc;
    double amax = 0.0;
    for (int j = 0; j < n_lat; j++) {
        const nf_fit_lattice *L = &lat[j];
        if (L->n_loop < 3) continue;
        double mx = L->n_loop - 2.0, a = L->fit.alpha, sd = L->fit.ratio_sd;
        int col = lattice_color(L->lattice, j);
        snprintf(label, sizeof label, "%s (n#dloop#u = %d): α = %.3g", L->lattice,
                 L->n_loop, a);
        if ((rc = nf_plot_series(p, &mx, &a, 1, label, col, NF_PLOT_MARKERS)) < 0)
            goto done;
        if (sd > 0) { /* the spread over the cases */
            double ex[2] = {mx, mx}, ey[2] = {a - sd, a + sd};
            if ((rc = nf_plot_series(p, ex, ey, 2, NULL, col, NF_PLOT_SOLID)) < 0)
                goto done;
        }
        amax = fmax(amax, a + sd);
    }
    if (loop->n > 0 && isfinite(loop->c)) {
        double lx[2] = {0.0, 4.5}, ly[2] = {0.0, 4.5 * loop->c};
        snprintf(label, sizeof label, "α = %.3g (n#dloop#u − 2), R#u2#d = %.4f", loop->c,
                 loop->r2);
        if ((rc = nf_plot_series(p, lx, ly, 2, label, LT_COLOR, NF_PLOT_DASHED)) < 0)
            goto done;
        amax = fmax(amax, ly[1]);
    }
    nf_plot_xrange(p, 0.0, 4.6);
    nf_plot_yrange(p, 0.0, amax > 0 ? 1.1 * amax : 1.0);
    rc = nf_plot_note(p, 0.36, 0.05, "bars: ± one standard deviation over the cases");
    if (rc >= 0) rc = nf_plot_write(p, path);
done:
    nf_plot_destroy(&p);
    return rc;
}

int nf_figure_network(const nf_state *critical, const nf_strand *s,
                      const nf_puretest_result *r, int tip, const char *path) {
    if (!critical || !critical->net || !critical->x)
        return nf_error(NF_EINVAL, "figure '%s': no critical state", path);
    const nf_network *net = critical->net;
    const int d = net->dim;
    nf_strand_info in;
    nf_strand_get_info(s, &in);
    double *v = malloc((size_t)(net->n_strands > 0 ? net->n_strands : 1) * sizeof *v);
    if (!v) return nf_error(NF_ENOMEM, "figure '%s': out of memory", path);
    for (int64_t k = 0; k < net->n_strands; k++) {
        if (net->broken[k]) {
            v[k] = NAN;
            continue;
        }
        double vec[3]; /* 3D: z and the periodic offset count */
        double L = nf_network_strand_vector(net, critical->x, k, vec), m = net->span[k],
               u = 0.0;
        nf_strand_eval(s, L / m, NULL, NULL, &u);
        /* a coarse strand stores E = w m u(L/m) for the w m fine strands it stands
         * for: colour by the energy of each of them, u(L/m), comparable across
         * levels */
        v[k] = u / in.U_strand;
    }
    double win[4], *wp = NULL;
    char title[256];
    if (tip) {
        /* around the deformed midpoint of the critical strand */
        double cx = 0.5 * net->w0, cy = 0.5 * critical->h;
        int64_t c = r ? r->critical_strand : -1;
        if (c >= 0 && c < net->n_strands) {
            const double *a = critical->x + d * net->ends[2 * c];
            const double *b = critical->x + d * net->ends[2 * c + 1];
            cx = 0.5 * (a[0] + b[0]), cy = 0.5 * (a[1] + b[1]);
        }
        /* a few L_f around the tip (the bridging strand is L_f long), at least
         * 10 strands, at most the sample; the tip at a quarter of the width,
         * since the open crack on its left is empty */
        double half = fmin(fmax(3.0 * in.L_f, 10.0 * in.L0), 0.5 * net->w0);
        double x0 = cx - 0.5 * half, pad = 0.02 * net->w0;
        if (x0 + 2.0 * half > net->w0 + pad) x0 = net->w0 + pad - 2.0 * half;
        if (x0 < -pad) x0 = -pad;
        win[0] = x0, win[1] = x0 + 2.0 * half;
        win[2] = cy - 0.75 * half, win[3] = cy + 0.75 * half;
        wp = win;
        snprintf(title, sizeof title, "Crack tip at h#dc#u = %.4g h#d0#u: stored energy",
                 critical->h / net->h0);
    } else {
        snprintf(title, sizeof title,
                 "Notched sample at h#dc#u = %.4g h#d0#u: stored energy",
                 critical->h / net->h0);
    }
    int rc =
        nf_plot_network_range(critical, v, 0.0, 1.0, title, "u / U#dstrand#u", wp, path);
    free(v);
    return rc;
}

int nf_figure_strand_laws(const nf_strand *s, const double *K2_over_K1, int n,
                          const char *path) {
    nf_strand_info in;
    nf_strand_get_info(s, &in);
    nf_plot *p = NULL;
    double x[CURVE_POINTS], y[CURVE_POINTS];
    char label[96];
    double Lx_over_Lf = in.law == NF_LAW_MFJC ? in.Lx / in.L_f : 0.5;
    double L_start = in.reference == NF_REF_STRESS_FREE ? in.L0 : 1e-3 * in.L_f;
    int rc = nf_plot_create("Strand laws at the same rupture point", "L / L#df#u",
                            "f / f#df#u", NF_PLOT_LINEAR, NF_PLOT_LINEAR, &p);
    if (rc < 0) return rc;
    for (int j = 0; j < n; j++) {
        nf_strand_params sp;
        nf_strand *law = NULL;
        nf_strand_params_init(&sp);
        sp.law = NF_LAW_MFJC;
        sp.reference = in.reference;
        sp.f_f = in.f_f, sp.L_f = in.L_f, sp.L0 = in.L0;
        sp.nonlinearity = K2_over_K1[j], sp.Lx_over_Lf = Lx_over_Lf;
        if ((rc = nf_strand_create(&sp, &law)) < 0) goto done;
        for (int i = 0; i < CURVE_POINTS; i++) {
            double L = L_start + (in.L_f - L_start) * i / (CURVE_POINTS - 1.0), f = 0;
            nf_strand_eval(law, L, &f, NULL, NULL);
            x[i] = L / in.L_f, y[i] = f / in.f_f;
        }
        nf_strand_destroy(&law);
        snprintf(label, sizeof label, "K#d2#u/K#d1#u = %g", K2_over_K1[j]);
        if ((rc = nf_plot_series(p, x, y, CURVE_POINTS, label, j % 6, NF_PLOT_SOLID)) < 0)
            goto done;
    }
    for (int i = 0; i < CURVE_POINTS; i++) {
        double L = L_start + (in.L_f - L_start) * i / (CURVE_POINTS - 1.0), f = 0;
        nf_strand_eval(s, L, &f, NULL, NULL);
        x[i] = L / in.L_f, y[i] = f / in.f_f;
    }
    if ((rc = nf_plot_series(p, x, y, CURVE_POINTS, "this case", LT_COLOR,
                             NF_PLOT_DASHED)) < 0)
        goto done;
    nf_plot_xrange(p, 0.0, 1.02);
    nf_plot_yrange(p, 0.0, 1.05);
    snprintf(label, sizeof label, "L#df#u/L#d0#u = %.3g, L#dx#u/L#df#u = %.3g",
             in.L_f / in.L0, Lx_over_Lf);
    rc = nf_plot_note(p, 0.04, 0.55, label);
    if (rc >= 0) rc = nf_plot_write(p, path);
done:
    nf_plot_destroy(&p);
    return rc;
}

int nf_figure_loading(const nf_curve *notched, const nf_curve *unnotched,
                      const nf_puretest_result *r, const char *path) {
    nf_plot *p = NULL;
    int rc = nf_plot_create("Pure-shear loading", "h / h#d0#u",
                            "nominal stress s = F / w#d0#u  [force/length]",
                            NF_PLOT_LINEAR, NF_PLOT_LINEAR, &p);
    if (rc < 0) return rc;
    const nf_curve *c[2] = {unnotched, notched};
    const char *names[2] = {"un-notched", "notched"};
    double smax = 0.0;
    for (int k = 0; k < 2; k++) {
        if (!c[k] || c[k]->n == 0) continue;
        double *x = malloc((size_t)c[k]->n * sizeof *x);
        if (!x) {
            rc = nf_error(NF_ENOMEM, "figure '%s': out of memory", path);
            goto done;
        }
        for (int64_t i = 0; i < c[k]->n; i++) {
            x[i] = c[k]->h[i] / r->h0;
            smax = fmax(smax, c[k]->s[i]);
        }
        rc = nf_plot_series(p, x, c[k]->s, c[k]->n, names[k], k, NF_PLOT_SOLID);
        free(x);
        if (rc < 0) goto done;
    }
    if (r->h_c > 0 && smax > 0) {
        double hx[2] = {r->h_c_over_h0, r->h_c_over_h0}, hy[2] = {0.0, smax};
        char label[96];
        snprintf(label, sizeof label, "h#dc#u = %.5g h#d0#u", r->h_c_over_h0);
        if ((rc = nf_plot_series(p, hx, hy, 2, label, LT_COLOR, NF_PLOT_DASHED)) < 0)
            goto done;
    }
    rc = nf_plot_write(p, path);
done:
    nf_plot_destroy(&p);
    return rc;
}

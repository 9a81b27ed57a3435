/* plot.c - figures with PLplot 5.15: x-y plots and network drawings, each
 * rendered twice, as PNG (pngcairo) and SVG (svgcairo, or PLplot's own svg
 * driver when cairo's is missing) (plot.h).
 *
 * Method. A plot only records its series; nf_plot_write() draws it through
 * plot_device.c (a fresh PLplot stream per file, a temporary renamed into
 * place). Look: white background, black axes and text, a light grey
 * grid, sans-serif text sized for a 1200 x 900 px PNG (about a 6-inch figure
 * at 200 dpi), lines 2.5 px, markers shaped as well as coloured. Colours are
 * the Okabe-Ito palette (Okabe & Ito 2008, "Color Universal Design"), which
 * stays distinguishable under the common colour-vision deficiencies; the
 * continuous map is viridis (perceptually uniform, grey-scale monotone).
 * Log axes: the data are plotted as log10 and the axis labelled in powers
 * of ten; non-positive values are dropped from a log axis (a line is broken
 * there, as it is at non-finite values).
 *
 * Failure: NF_EIO from the rendering (plot_device.c), NF_ENOMEM.
 * Not thread-safe: PLplot's state is global.
 */
#include "netfrac/plot.h"

#include <math.h>
#include <plplot/plplot.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app/plot_device.h"
#include "netfrac/config.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"

/* Marker per colour index: shape redundancy for print and colour blindness. */
static const char *const markers[NF_PLOT_COLORS] = {"●", "■", "▲", "◆",
                                                    "▼", "○", "□", "△"};

typedef struct series {
    double *x, *y, *y2; /* size n each; y2: upper edge of an area, else NULL */
    int64_t n;
    char *label; /* NULL: no legend entry */
    int color, style;
} series;

typedef struct note {
    double fx, fy;
    char *text;
} note;

struct nf_plot {
    char *title, *xlabel, *ylabel;
    nf_plot_scale xscale, yscale;
    int have_xr, have_yr;
    double xr[2], yr[2]; /* fixed ranges, data units */
    series *s;           /* size cap */
    int n, cap;
    note *notes; /* size n_notes */
    int n_notes;
};

/* ---- small helpers ------------------------------------------------------- */

static char *dup_str(const char *s) {
    if (!s) return NULL;
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

static int clamp_color(int c) {
    return ((c % NF_PLOT_COLORS) + NF_PLOT_COLORS) % NF_PLOT_COLORS;
}

/* A value on an axis: log10 on a log axis, NAN when not drawable. */
static double axis_value(double v, nf_plot_scale sc) {
    if (!isfinite(v)) return NAN;
    if (sc == NF_PLOT_LOG) return v > 0.0 ? log10(v) : NAN;
    return v;
}

/* ---- x-y plots ------------------------------------------------------------ */

int nf_plot_create(const char *title, const char *xlabel, const char *ylabel,
                   nf_plot_scale xscale, nf_plot_scale yscale, nf_plot **out) {
    *out = NULL;
    nf_plot *p = calloc(1, sizeof *p);
    if (!p) return nf_error(NF_ENOMEM, "out of memory creating a plot");
    p->title = dup_str(title ? title : "");
    p->xlabel = dup_str(xlabel ? xlabel : "");
    p->ylabel = dup_str(ylabel ? ylabel : "");
    p->xscale = xscale == NF_PLOT_LOG ? NF_PLOT_LOG : NF_PLOT_LINEAR;
    p->yscale = yscale == NF_PLOT_LOG ? NF_PLOT_LOG : NF_PLOT_LINEAR;
    if (!p->title || !p->xlabel || !p->ylabel) {
        nf_plot_destroy(&p);
        return nf_error(NF_ENOMEM, "out of memory creating a plot");
    }
    *out = p;
    return NF_OK;
}

void nf_plot_destroy(nf_plot **pp) {
    if (!pp || !*pp) return;
    nf_plot *p = *pp;
    for (int i = 0; i < p->n; i++) {
        free(p->s[i].x), free(p->s[i].y), free(p->s[i].y2), free(p->s[i].label);
    }
    for (int i = 0; i < p->n_notes; i++)
        free(p->notes[i].text);
    free(p->s), free(p->notes);
    free(p->title), free(p->xlabel), free(p->ylabel);
    free(p);
    *pp = NULL;
}

void nf_plot_xrange(nf_plot *p, double lo, double hi) {
    p->have_xr = lo < hi;
    p->xr[0] = lo, p->xr[1] = hi;
}

void nf_plot_yrange(nf_plot *p, double lo, double hi) {
    p->have_yr = lo < hi;
    p->yr[0] = lo, p->yr[1] = hi;
}

static int add_series(nf_plot *p, const double *x, const double *y, const double *y2,
                      int64_t n, const char *label, int color, int style) {
    if (n < 0) return nf_error(NF_EINVAL, "plot series: %lld points", (long long)n);
    if (p->n == p->cap) {
        int cap = p->cap ? 2 * p->cap : 8;
        series *s = realloc(p->s, (size_t)cap * sizeof *s);
        if (!s) return nf_error(NF_ENOMEM, "out of memory adding a plot series");
        p->s = s, p->cap = cap;
    }
    series *s = &p->s[p->n];
    memset(s, 0, sizeof *s);
    size_t bytes = (size_t)(n > 0 ? n : 1) * sizeof(double);
    s->x = malloc(bytes);
    s->y = malloc(bytes);
    s->y2 = y2 ? malloc(bytes) : NULL;
    s->label = label ? dup_str(label) : NULL;
    if (!s->x || !s->y || (y2 && !s->y2) || (label && !s->label)) {
        free(s->x), free(s->y), free(s->y2), free(s->label);
        return nf_error(NF_ENOMEM, "out of memory adding a plot series");
    }
    if (n > 0) {
        memcpy(s->x, x, (size_t)n * sizeof *x);
        memcpy(s->y, y, (size_t)n * sizeof *y);
        if (y2) memcpy(s->y2, y2, (size_t)n * sizeof *y2);
    }
    s->n = n;
    s->color = clamp_color(color);
    s->style = style;
    p->n++;
    return NF_OK;
}

int nf_plot_series(nf_plot *p, const double *x, const double *y, int64_t n,
                   const char *label, int color, int style) {
    return add_series(p, x, y, NULL, n, label, color, style);
}

int nf_plot_area(nf_plot *p, const double *x, const double *y_lo, const double *y_hi,
                 int64_t n, const char *label, int color) {
    return add_series(p, x, y_lo, y_hi, n, label, color, NF_PLOT_SOLID);
}

int nf_plot_note(nf_plot *p, double fx, double fy, const char *text) {
    note *nn = realloc(p->notes, (size_t)(p->n_notes + 1) * sizeof *nn);
    if (!nn) return nf_error(NF_ENOMEM, "out of memory adding a plot note");
    p->notes = nn;
    char *t = dup_str(text ? text : "");
    if (!t) return nf_error(NF_ENOMEM, "out of memory adding a plot note");
    p->notes[p->n_notes++] = (note){fx, fy, t};
    return NF_OK;
}

/* Axis range in axis units (log10 on a log axis) from the data or the fixed
 * range; padded so that markers are not cut. */
static void axis_range(const nf_plot *p, int axis, double out[2]) {
    nf_plot_scale sc = axis == 0 ? p->xscale : p->yscale;
    int fixed = axis == 0 ? p->have_xr : p->have_yr;
    const double *fr = axis == 0 ? p->xr : p->yr;
    if (fixed) {
        double a = axis_value(fr[0], sc), b = axis_value(fr[1], sc);
        if (isfinite(a) && isfinite(b) && a < b) {
            out[0] = a, out[1] = b;
            return;
        }
    }
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < p->n; i++) {
        const series *s = &p->s[i];
        for (int64_t k = 0; k < s->n; k++) {
            double v[2] = {axis == 0 ? s->x[k] : s->y[k],
                           axis == 0 ? s->x[k] : (s->y2 ? s->y2[k] : s->y[k])};
            for (int j = 0; j < 2; j++) {
                double a = axis_value(v[j], sc);
                if (!isfinite(a)) continue;
                lo = fmin(lo, a), hi = fmax(hi, a);
            }
        }
    }
    if (!(lo <= hi)) lo = 0.0, hi = 1.0; /* no data */
    if (hi - lo < 1e-12 * fmax(1.0, fabs(hi))) {
        double d = sc == NF_PLOT_LOG ? 0.5 : (lo != 0.0 ? 0.1 * fabs(lo) : 1.0);
        lo -= d, hi += d;
    }
    double pad = 0.04 * (hi - lo);
    out[0] = lo - pad, out[1] = hi + pad;
}

/* Draw a polyline through the drawable points, broken at the others. */
static void draw_line(const double *x, const double *y, int64_t n, nf_plot_scale xs,
                      nf_plot_scale ys, PLFLT *bx, PLFLT *by) {
    int64_t m = 0;
    for (int64_t k = 0; k <= n; k++) {
        double a = k < n ? axis_value(x[k], xs) : NAN;
        double b = k < n ? axis_value(y[k], ys) : NAN;
        if (isfinite(a) && isfinite(b)) {
            bx[m] = a, by[m] = b, m++;
            continue;
        }
        if (m > 1) plline((PLINT)m, bx, by);
        m = 0;
    }
}

/* A marker centred exactly at world (x, y): the shape of colour c (filled
 * circle, square, triangle, diamond, triangle down; open circle, square,
 * triangle), MARKER_PX in radius whatever the axes. */
#define MARKER_PX 11.0
static void draw_marker(double x, double y, int c) {
    PLFLT wx0, wx1, wy0, wy1, nx0, nx1, ny0, ny1, px[33], py[33];
    plgvpw(&wx0, &wx1, &wy0, &wy1);
    plgvpd(&nx0, &nx1, &ny0, &ny1);
    double sx = MARKER_PX * (wx1 - wx0) / ((nx1 - nx0) * PAGE_W); /* world per px */
    double sy = MARKER_PX * (wy1 - wy0) / ((ny1 - ny0) * PAGE_H);
    static const int sides[NF_PLOT_COLORS] = {32, 4, 3, 4, 3, 32, 4, 3};
    /* first vertex, in turns: square on its side, triangles on a vertex */
    static const double start[NF_PLOT_COLORS] = {0, 0.125, 0.25, 0, 0.75, 0, 0.125, 0.25};
    static const double size[NF_PLOT_COLORS] = {1.0, 1.2, 1.3, 1.3, 1.3, 1.0, 1.2, 1.3};
    int n = sides[c];
    for (int i = 0; i <= n; i++) {
        double t = 2.0 * M_PI * ((double)i / n + start[c]);
        px[i] = x + size[c] * sx * cos(t);
        py[i] = y + size[c] * sy * sin(t);
    }
    if (c >= 5) { /* open */
        plwidth(2.0);
        plline(n + 1, px, py);
    } else {
        plfill(n, px, py);
    }
}

/* Major tick interval and subintervals of an axis: PLplot's choice (0, 0),
 * except on a log axis of many decades, whose labels would collide: every
 * 2nd, 3rd, 5th or 10th decade labelled, a minor tick at every decade. */
#define MAX_LOG_LABELS 8
static void ticks(nf_plot_scale sc, const double r[2], double *tick, int *nsub) {
    static const int steps[4] = {2, 3, 5, 10};
    double span = r[1] - r[0];
    *tick = 0.0, *nsub = 0;
    if (sc != NF_PLOT_LOG || span <= MAX_LOG_LABELS) return;
    for (int i = 0; i < 4; i++) {
        *tick = steps[i], *nsub = steps[i];
        if (span / steps[i] <= MAX_LOG_LABELS) break;
    }
}

/* Labels of a log axis drawn without PLplot's "l" (many decades): 10^n. */
static void decade_label(PLINT axis, PLFLT value, char *label, PLINT length,
                         PLPointer data) {
    snprintf(label, (size_t)length, "10#u%ld#d", lround(value));
}

/* The axes of a plot: ranges, tick spacing and subticks, PLplot's box
 * options for the axes (xopt, yopt) and the grid (gx, gy). */
typedef struct frame {
    double xr[2], yr[2], xt, yt;
    int xs, ys;
    char xopt[16], yopt[16], gx[8], gy[8];
} frame;

static void frame_of(const nf_plot *p, frame *f) {
    axis_range(p, 0, f->xr);
    axis_range(p, 1, f->yr);
    ticks(p->xscale, f->xr, &f->xt, &f->xs);
    ticks(p->yscale, f->yr, &f->yt, &f->ys);
    /* log axes: PLplot's "l" labels every decade; over many decades ticks()
     * spaces them and decade_label() writes them ("o": custom labels) */
    const char *lx = p->xscale != NF_PLOT_LOG ? "" : f->xt > 0 ? "o" : "l";
    const char *ly = p->yscale != NF_PLOT_LOG ? "" : f->yt > 0 ? "o" : "l";
    snprintf(f->xopt, sizeof f->xopt, "bcnst%s", lx);
    snprintf(f->yopt, sizeof f->yopt, "bcnstv%s", ly);
    snprintf(f->gx, sizeof f->gx, "g%s", f->xt > 0 ? "" : lx);
    snprintf(f->gy, sizeof f->gy, "g%s", f->yt > 0 ? "" : ly);
}

/* The areas between y and y2, under everything (bx, by: room for 2 n + 2
 * points of the longest series). */
static void draw_areas(const nf_plot *p, PLFLT *bx, PLFLT *by) {
    for (int i = 0; i < p->n; i++) {
        const series *s = &p->s[i];
        if (!s->y2) continue;
        int64_t m = 0;
        for (int64_t k = 0; k < s->n; k++) {
            double a = axis_value(s->x[k], p->xscale), b = axis_value(s->y[k], p->yscale);
            if (isfinite(a) && isfinite(b)) bx[m] = a, by[m] = b, m++;
        }
        for (int64_t k = s->n - 1; k >= 0; k--) {
            double a = axis_value(s->x[k], p->xscale),
                   b = axis_value(s->y2[k], p->yscale);
            if (isfinite(a) && isfinite(b)) bx[m] = a, by[m] = b, m++;
        }
        if (m >= 3) {
            plcol0(C_AREA + s->color);
            plfill((PLINT)m, bx, by);
        }
    }
}

/* The lines and markers. */
static void draw_series(const nf_plot *p, PLFLT *bx, PLFLT *by) {
    for (int i = 0; i < p->n; i++) {
        const series *s = &p->s[i];
        if (s->y2) continue;
        plcol0(C_PAL + s->color);
        if (s->style == NF_PLOT_MARKERS) {
            for (int64_t k = 0; k < s->n; k++) {
                double a = axis_value(s->x[k], p->xscale),
                       b = axis_value(s->y[k], p->yscale);
                if (!isfinite(a) || !isfinite(b)) continue;
                draw_marker(a, b, s->color);
            }
        } else {
            plwidth(LINE_W);
            pllsty(s->style == NF_PLOT_DASHED ? 3 : 1);
            draw_line(s->x, s->y, s->n, p->xscale, p->yscale, bx, by);
            pllsty(1);
        }
    }
}

/* The axes, their labels, the title and the notes. */
static void draw_labels(const nf_plot *p, const frame *f) {
    plcol0(C_FG);
    plwidth(AXIS_W);
    plbox(f->xopt, f->xt, f->xs, f->yopt, f->yt, f->ys);
    plmtex("b", 3.0, 0.5, 0.5, p->xlabel);
    plmtex("l", 5.0, 0.5, 0.5, p->ylabel);
    plschr(0.0, CHAR_SCALE * 1.15);
    plmtex("t", 1.4, 0.5, 0.5, p->title);
    plschr(0.0, CHAR_SCALE);
    plschr(0.0, CHAR_SCALE * 0.85);
    for (int i = 0; i < p->n_notes; i++) {
        const note *nt = &p->notes[i];
        plptex(f->xr[0] + nt->fx * (f->xr[1] - f->xr[0]),
               f->yr[0] + nt->fy * (f->yr[1] - f->yr[0]), 1.0, 0.0, 0.0, nt->text);
    }
    plschr(0.0, CHAR_SCALE);
}

/* The legend of the labelled series, top left. */
static void draw_legend(const nf_plot *p) {
    int nl = 0;
    for (int i = 0; i < p->n; i++)
        if (p->s[i].label) nl++;
    if (nl > 0) {
        PLINT *opt = calloc((size_t)nl, sizeof *opt),
              *tcol = calloc((size_t)nl, sizeof *tcol);
        PLINT *lcol = calloc((size_t)nl, sizeof *lcol),
              *lsty = calloc((size_t)nl, sizeof *lsty);
        PLINT *bcol = calloc((size_t)nl, sizeof *bcol),
              *bpat = calloc((size_t)nl, sizeof *bpat);
        PLINT *snum = calloc((size_t)nl, sizeof *snum),
              *scol = calloc((size_t)nl, sizeof *scol);
        PLFLT *lw = calloc((size_t)nl, sizeof *lw), *ss = calloc((size_t)nl, sizeof *ss);
        PLFLT *bsc = calloc((size_t)nl, sizeof *bsc),
              *blw = calloc((size_t)nl, sizeof *blw);
        const char **text = calloc((size_t)nl, sizeof *text),
                   **sym = calloc((size_t)nl, sizeof *sym);
        if (opt && tcol && lcol && lsty && bcol && bpat && snum && scol && lw && ss &&
            bsc && blw && text && sym) {
            int j = 0;
            for (int i = 0; i < p->n; i++) {
                const series *s = &p->s[i];
                if (!s->label) continue;
                text[j] = s->label;
                tcol[j] = C_FG;
                sym[j] = markers[s->color];
                snum[j] = 1, ss[j] = 1.0, scol[j] = C_PAL + s->color;
                lcol[j] = C_PAL + s->color, lw[j] = LINE_W;
                lsty[j] = s->style == NF_PLOT_DASHED ? 3 : 1;
                bcol[j] = C_AREA + s->color, bpat[j] = 0, bsc[j] = 1.0, blw[j] = 1.0;
                opt[j] = s->y2                         ? PL_LEGEND_COLOR_BOX
                         : s->style == NF_PLOT_MARKERS ? PL_LEGEND_SYMBOL
                                                       : PL_LEGEND_LINE;
                j++;
            }
            PLFLT w, h;
            pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
                     PL_POSITION_TOP | PL_POSITION_LEFT | PL_POSITION_INSIDE, 0.02, 0.02,
                     0.06, C_BG, C_FG, 1, 0, 0, nl, opt, 0.8, 1.0, 1.7, 0.0, tcol,
                     (const char *const *)text, bcol, bpat, bsc, blw, lcol, lsty, lw,
                     scol, ss, snum, (const char *const *)sym);
        }
        free(opt), free(tcol), free(lcol), free(lsty), free(bcol), free(bpat), free(snum);
        free(scol), free(lw), free(ss), free(bsc), free(blw), free(text), free(sym);
    }
}

static void draw_plot(const void *ctx) {
    const nf_plot *p = ctx;
    frame f;
    frame_of(p, &f);
    int64_t nmax = 2;
    for (int i = 0; i < p->n; i++)
        if (2 * p->s[i].n + 2 > nmax) nmax = 2 * p->s[i].n + 2;
    PLFLT *bx = malloc((size_t)nmax * sizeof *bx),
          *by = malloc((size_t)nmax * sizeof *by);
    if (!bx || !by) {
        free(bx), free(by);
        return; /* nothing drawn: render() reports an empty file or a blank figure */
    }
    plslabelfunc(decade_label, NULL);
    plvpor(0.15, 0.96, 0.13, 0.91);
    plwind(f.xr[0], f.xr[1], f.yr[0], f.yr[1]);
    /* grid */
    plcol0(C_GRID);
    plwidth(1.0);
    plbox(f.gx, f.xt, f.xs, f.gy, f.yt, f.ys);
    draw_areas(p, bx, by);
    draw_series(p, bx, by);
    draw_labels(p, &f);
    draw_legend(p);
    free(bx), free(by);
}

int nf_plot_write(nf_plot *p, const char *path) {
    return nf__plot_render(path, draw_plot, p);
}

/* ---- networks --------------------------------------------------------------- */

typedef struct net_ctx {
    const nf_state *st;
    const double *value;
    const char *title, *bar_label;
    double win[4]; /* xmin, xmax, ymin, ymax */
    double vmin, vmax;
} net_ctx;

static void draw_network(const void *ctx) {
    const net_ctx *c = ctx;
    const nf_network *net = c->st->net;
    const double *x = c->st->x;
    const int d = net->dim;
    double ww = c->win[1] - c->win[0], wh = c->win[3] - c->win[2];
    /* the viewport keeps the aspect ratio; room on the right for the bar */
    double page_aspect = (double)PAGE_H / PAGE_W;
    double vx0 = 0.10, vx1 = 0.80, vy0 = 0.11, vy1 = 0.87;
    double want = wh / ww; /* height / width of the window */
    double have = (vy1 - vy0) * page_aspect / (vx1 - vx0);
    if (want > have) { /* too tall: narrow it */
        double w = (vy1 - vy0) * page_aspect / want;
        double mid = 0.5 * (vx0 + vx1);
        vx0 = mid - 0.5 * w, vx1 = mid + 0.5 * w;
    } else {
        double h = (vx1 - vx0) * want / page_aspect;
        double mid = 0.5 * (vy0 + vy1);
        vy0 = mid - 0.5 * h, vy1 = mid + 0.5 * h;
    }
    plvpor(vx0, vx1, vy0, vy1);
    plwind(c->win[0], c->win[1], c->win[2], c->win[3]);
    plwidth(SEG_W);
    double span = c->vmax > c->vmin ? c->vmax - c->vmin : 1.0;
    for (int64_t s = 0; s < net->n_strands; s++) {
        if (net->broken[s] || !isfinite(c->value[s])) continue;
        const double *a = x + d * net->ends[2 * s], *b = x + d * net->ends[2 * s + 1];
        if (fmax(a[0], b[0]) < c->win[0] || fmin(a[0], b[0]) > c->win[1] ||
            fmax(a[1], b[1]) < c->win[2] || fmin(a[1], b[1]) > c->win[3])
            continue;
        double t = (c->value[s] - c->vmin) / span;
        plcol1(t < 0.0 ? 0.0 : t > 1.0 ? 1.0 : t);
        pljoin(a[0], a[1], b[0], b[1]);
    }
    plcol0(C_FG);
    plwidth(AXIS_W);
    plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
    plmtex("b", 3.0, 0.5, 0.5, "x");
    plmtex("l", 3.2, 0.5, 0.5, "y");
    plschr(0.0, CHAR_SCALE * 1.15);
    plmtex("t", 2.0, 0.5, 0.5, c->title ? c->title : "");
    plschr(0.0, CHAR_SCALE);
    /* colour bar */
    PLFLT cw, ch;
    PLINT lopt[1] = {PL_COLORBAR_LABEL_RIGHT};
    const char *lab[1] = {c->bar_label ? c->bar_label : ""};
    const char *aopt[1] = {"bcvtm"};
    PLFLT ticks[1] = {0.0};
    PLINT sub[1] = {0}, nval[1] = {2};
    PLFLT vals[2] = {c->vmin, c->vmax > c->vmin ? c->vmax : c->vmin + 1.0};
    const PLFLT *vrow[1] = {vals};
    plcolorbar(&cw, &ch, PL_COLORBAR_GRADIENT | PL_COLORBAR_ORIENT_TOP,
               PL_POSITION_VIEWPORT | PL_POSITION_OUTSIDE | PL_POSITION_RIGHT, 0.03, 0.0,
               0.035, vy1 - vy0 < 0.5 ? 0.5 / (vy1 - vy0) : 1.0, C_BG, C_FG, 1, 0.0, 0.0,
               0, 0.0, 1, lopt, (const char *const *)lab, 1, (const char *const *)aopt,
               ticks, sub, nval, (const PLFLT *const *)vrow);
}

int nf_plot_network(const nf_state *st, const double *value, const char *title,
                    const char *bar_label, const double *window, const char *path) {
    return nf_plot_network_range(st, value, NAN, NAN, title, bar_label, window, path);
}

int nf_plot_network_range(const nf_state *st, const double *value, double vmin,
                          double vmax, const char *title, const char *bar_label,
                          const double *window, const char *path) {
    if (!st || !st->net || !st->x || !value)
        return nf_error(NF_EINVAL, "network figure '%s': no state to draw", path);
    const nf_network *net = st->net;
    const int d = net->dim;
    net_ctx c = {st, value, title, bar_label, {0}, INFINITY, -INFINITY};
    if (window) {
        memcpy(c.win, window, sizeof c.win);
    } else {
        c.win[0] = c.win[2] = INFINITY, c.win[1] = c.win[3] = -INFINITY;
        for (int64_t i = 0; i < net->n_nodes; i++) {
            c.win[0] = fmin(c.win[0], st->x[d * i]),
            c.win[1] = fmax(c.win[1], st->x[d * i]);
            c.win[2] = fmin(c.win[2], st->x[d * i + 1]);
            c.win[3] = fmax(c.win[3], st->x[d * i + 1]);
        }
        double pad = 0.02 * fmax(c.win[1] - c.win[0], c.win[3] - c.win[2]);
        c.win[0] -= pad, c.win[1] += pad, c.win[2] -= pad, c.win[3] += pad;
    }
    if (!(c.win[1] > c.win[0]) || !(c.win[3] > c.win[2]) || !isfinite(c.win[0]) ||
        !isfinite(c.win[1]) || !isfinite(c.win[2]) || !isfinite(c.win[3]))
        return nf_error(NF_EINVAL,
                        "network figure '%s': window {%g, %g, %g, %g} is empty "
                        "(expected xmin < xmax, ymin < ymax)",
                        path, c.win[0], c.win[1], c.win[2], c.win[3]);
    /* colour scale over the strands in the window */
    for (int64_t s = 0; s < net->n_strands; s++) {
        if (net->broken[s] || !isfinite(value[s])) continue;
        const double *a = st->x + d * net->ends[2 * s],
                     *b = st->x + d * net->ends[2 * s + 1];
        if (fmax(a[0], b[0]) < c.win[0] || fmin(a[0], b[0]) > c.win[1] ||
            fmax(a[1], b[1]) < c.win[2] || fmin(a[1], b[1]) > c.win[3])
            continue;
        c.vmin = fmin(c.vmin, value[s]), c.vmax = fmax(c.vmax, value[s]);
    }
    if (!(c.vmin <= c.vmax)) c.vmin = 0.0, c.vmax = 1.0;
    if (isfinite(vmin) && isfinite(vmax) && vmin < vmax) c.vmin = vmin, c.vmax = vmax;
    return nf__plot_render(path, draw_network, &c);
}

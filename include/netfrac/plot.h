/* plot.h - figures: x-y plots and network drawings, each written as PNG
 * and SVG (PLplot's cairo drivers), readable without editing.
 *
 * A plot records its series; nf_plot_write() renders it twice (PNG, SVG)
 * to temporary names and renames them into place, so a failed figure leaves
 * nothing behind. Colours are indices into one fixed, colour-blind-safe
 * palette (NF_PLOT_COLORS entries); style flags choose line or markers. */
#ifndef NETFRAC_PLOT_H
#define NETFRAC_PLOT_H

#include <stdint.h>

#include "netfrac/puretest.h"

#define NF_PLOT_COLORS 8

typedef enum nf_plot_scale { NF_PLOT_LINEAR = 0, NF_PLOT_LOG } nf_plot_scale;

enum {
    NF_PLOT_SOLID = 0,  /* solid line */
    NF_PLOT_DASHED = 1, /* dashed line */
    NF_PLOT_MARKERS = 2 /* markers only, no line */
};

typedef struct nf_plot nf_plot;

/* A plot with a title and axis labels (PLplot text escapes allowed, e.g.
 * "#fiΓ#fn" or "L#df#u"). Axis ranges are found from the data unless set. */
int nf_plot_create(const char *title, const char *xlabel, const char *ylabel,
                   nf_plot_scale xscale, nf_plot_scale yscale, nf_plot **out);
void nf_plot_destroy(nf_plot **p);

/* Fix an axis range (log axes: the data values, not their logarithms). */
void nf_plot_xrange(nf_plot *p, double lo, double hi);
void nf_plot_yrange(nf_plot *p, double lo, double hi);

/* A series of n points, drawn as a line or markers, with a legend label
 * (NULL: no legend entry). Data are copied. */
int nf_plot_series(nf_plot *p, const double *x, const double *y, int64_t n,
                   const char *label, int color, int style);

/* A shaded area between y_lo(x) and y_hi(x), drawn under the series. */
int nf_plot_area(nf_plot *p, const double *x, const double *y_lo, const double *y_hi,
                 int64_t n, const char *label, int color);

/* A line of text placed at a fraction (fx, fy) of the plot window. */
int nf_plot_note(nf_plot *p, double fx, double fy, const char *text);

/* Render to PATH.png and PATH.svg (PATH without extension). NF_EIO with the
 * path on failure. */
int nf_plot_write(nf_plot *p, const char *path);

/* Draw a network state: one segment per intact strand at its deformed
 * position, coloured by value[s] (size n_strands; NAN: not drawn) on a
 * continuous colour map with a labelled colour bar; window = {xmin, xmax,
 * ymin, ymax} in deformed coordinates (NULL: the whole sample). Writes
 * PATH.png and PATH.svg. */
int nf_plot_network(const nf_state *st, const double *value, const char *title,
                    const char *bar_label, const double *window, const char *path);

/* The same with the colour scale fixed to [vmin, vmax] (values outside take
 * the end colours) instead of the range of the drawn values. */
int nf_plot_network_range(const nf_state *st, const double *value, double vmin,
                          double vmax, const char *title, const char *bar_label,
                          const double *window, const char *path);

#endif

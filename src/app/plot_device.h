/* plot_device.h - private to app/: what the figures of plot.c share with
 * their rendering (plot_device.c): the page, the line widths, the colour
 * indices, and one call that draws a figure into PNG and SVG files.
 */
#ifndef NF_APP_PLOT_DEVICE_H
#define NF_APP_PLOT_DEVICE_H

#include "netfrac/plot.h"

#define PAGE_W     1200 /* PNG width [px]; SVG: the same number of points */
#define PAGE_H     900  /* PNG height [px] */
#define PAGE_DPI   90.0 /* PLplot's nominal resolution: sets the text size */
#define CHAR_SCALE 1.1  /* text height relative to PLplot's default */
#define LINE_W     2.5  /* series line width */
#define AXIS_W     1.2  /* axis and tick width */
#define SEG_W      2.0  /* network strand width */

/* cmap0 layout: 0 background, 1 text/axes, 2 grid, 3.. palette, then the
 * translucent palette for areas. */
enum { C_BG = 0, C_FG = 1, C_GRID = 2, C_PAL = 3, C_AREA = C_PAL + NF_PLOT_COLORS };
#define NCOL0 (C_AREA + NF_PLOT_COLORS)

/* Draws one figure into the current PLplot stream (ctx: the figure). */
typedef void (*nf__plot_draw)(const void *ctx);

/* path.png and path.svg drawn by draw, each through a fresh stream into a
 * temporary renamed into place; NF_EIO (the temporary removed) when PLplot
 * fails or a driver is missing. */
int nf__plot_render(const char *path, nf__plot_draw draw, const void *ctx);

#endif

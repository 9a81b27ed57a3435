/* plot_xy.c - draw x-y series given on the command line with netfrac's
 * plot module (PNG + SVG), for the benchmark scripts.
 * Usage: plot_xy PATH TITLE XLABEL YLABEL [ymin=A ymax=B] "label:x,y;..." ...
 * (log x axis; series past the 8 colours repeat them, dashed) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "netfrac/plot.h"
#include "netfrac/status.h"

int main(int argc, char **argv) {
    if (argc < 6) {
        fprintf(stderr, "usage: plot_xy PATH TITLE XLABEL YLABEL 'label:x,y;x,y' ...\n");
        return 2;
    }
    nf_plot *p = NULL;
    if (nf_plot_create(argv[2], argv[3], argv[4], NF_PLOT_LOG, NF_PLOT_LINEAR, &p) < 0) {
        fprintf(stderr, "plot_xy: %s\n", nf_error_message());
        return 1;
    }
    double ylo = NAN, yhi = NAN;
    int first = 5;
    for (; first < argc; first++) {
        if (sscanf(argv[first], "ymin=%lf", &ylo) == 1) continue;
        if (sscanf(argv[first], "ymax=%lf", &yhi) == 1) continue;
        break;
    }
    if (isfinite(ylo) && isfinite(yhi)) nf_plot_yrange(p, ylo, yhi);
    for (int a = first; a < argc; a++) {
        char *spec = strdup(argv[a]), *colon = strrchr(spec, ':');
        if (!colon) continue;
        *colon = '\0';
        double x[256], y[256];
        int n = 0;
        for (char *tok = strtok(colon + 1, ";"); tok && n < 256; tok = strtok(NULL, ";"))
            if (sscanf(tok, "%lf,%lf", &x[n], &y[n]) == 2) n++;
        /* past the palette, colours repeat with dashed lines */
        int dashed = a - first >= NF_PLOT_COLORS;
        nf_plot_series(p, x, y, n, spec, (a - first) % NF_PLOT_COLORS,
                       dashed ? NF_PLOT_DASHED : NF_PLOT_SOLID);
        nf_plot_series(p, x, y, n, NULL, (a - first) % NF_PLOT_COLORS, NF_PLOT_MARKERS);
        free(spec);
    }
    int rc = nf_plot_write(p, argv[1]);
    if (rc < 0) fprintf(stderr, "plot_xy: %s\n", nf_error_message());
    nf_plot_destroy(&p);
    return rc < 0 ? 1 : 0;
}

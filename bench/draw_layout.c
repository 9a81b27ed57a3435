/* draw_layout.c - picture of a coarse-grained sample for doc/methods.md §5:
 * every strand coloured by its level, hanging nodes visible as the ends of
 * finer strands on coarser edges.
 * Usage: draw_layout PATH [lattice] [layers] [fine_radius] [level_width] */
#include <stdio.h>
#include <stdlib.h>

#include "netfrac/coarse.h"
#include "netfrac/config.h"
#include "netfrac/plot.h"
#include "netfrac/status.h"

int main(int argc, char **argv) {
    if (argc < 2) {
        fprintf(stderr,
                "usage: draw_layout PATH [lattice] [layers] [fine_radius] [width]\n");
        return 2;
    }
    nf_case c;
    nf_case_default(&c);
    if (argc > 2) {
        char buf[64];
        snprintf(buf, sizeof buf, "network.lattice=%s", argv[2]);
        if (nf_case_set(&c, buf) < 0)
            return fprintf(stderr, "%s\n", nf_error_message()), 2;
    }
    c.lattice.layers = argc > 3 ? atoll(argv[3]) : 96;
    c.lattice.L0 = 1.0;
    nf_coarse_params cp = c.coarse;
    cp.fine_radius = argc > 4 ? atof(argv[4]) : 8;
    cp.level_width = argc > 5 ? atof(argv[5]) : 4;
    cp.tip_fraction = c.lattice.notch;
    nf_network *net = NULL;
    if (nf_coarse_build(&c.lattice, &cp, &net) < 0)
        return fprintf(stderr, "%s\n", nf_error_message()), 1;
    double *level = malloc(sizeof(double) * (size_t)net->n_strands);
    for (int64_t s = 0; s < net->n_strands; s++)
        level[s] = net->level[s];
    nf_state st = {net, net->X, net->h0};
    char title[128];
    snprintf(title, sizeof title, "coarse-grained %s sample, %lld layers: %lld nodes",
             nf_lattice_name(c.lattice.kind), (long long)c.lattice.layers,
             (long long)net->n_nodes);
    int rc = nf_plot_network(&st, level, title, "level (spacing 2#uL#d L#d0#u)", NULL,
                             argv[1]);
    if (rc < 0) fprintf(stderr, "%s\n", nf_error_message());
    free(level);
    nf_network_destroy(&net);
    return rc < 0 ? 1 : 0;
}

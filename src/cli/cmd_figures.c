/* cmd_figures.c - netfrac figures: a run and its standard figures (PNG, SVG). */
#include <stdio.h>

#include "netfrac/config.h"
#include "netfrac/figures.h"
#include "netfrac/io.h"
#include "netfrac/puretest.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"

#include "args.h"
#include "commands.h"
#include "runtest.h"

static const char usage_figures[] =
    "usage: netfrac figures [CASE.ini] [--set section.key=value ...] [--out DIR]\n"
    "\n"
    "Runs the case like `netfrac run` and also draws, as PNG and SVG in DIR:\n"
    "network_tip (the crack-tip region at h_c coloured by stored strand energy\n"
    "u/U_strand), network (the whole notched sample at h_c), loading (nominal\n"
    "stress against h/h0 of both samples) and strand_laws (the m-FJC law at the\n"
    "case's rupture point for K2/K1 = 1 ... 3e4, and the case's own law).\n"
    "\n"
    "  --set section.key=value   override one key (repeatable)\n"
    "  --out DIR                 output directory (default: out; created)\n"
    "  -h, --help                this help\n";

int cmd_figures(int argc, char **argv) {
    const char *dir = "out";
    const cli_opt opts[] = {CLI_OPT_SET, CLI_OPT_OUT(&dir), CLI_OPT_END};
    const cli_spec spec = {"figures", usage_figures, opts, 1, CLI_CASE};
    test_run t = {0};
    nf_strand_info info;
    int code = EXIT_RESULT;
    if (!cli_parse(&spec, argc, argv, &t.a, &code)) goto done;
    int rc = test_open(&t);
    if (rc >= 0) rc = nf_io_set_claim(&t.out, dir, "figures");
    if (rc < 0) {
        code = fail(rc);
        goto done;
    }
    code =
        run_critical("figures", &t.c, t.s, &t.r, &t.notched, &t.unnotched, &t.critical);
    if (code) goto done;
    /* the run's files and the figures: one set */
    rc = nf_io_set_stage(&t.out);
    if (rc >= 0)
        rc = nf_io_write_run_files(
            t.out.stage, &t.c, t.s, &t.r, t.c.write_curves ? &t.notched : NULL,
            t.c.write_curves ? &t.unnotched : NULL, t.c.write_vtk ? &t.critical : NULL);
    static const char *const names[4] = {"network_tip", "network", "loading",
                                         "strand_laws"};
    static const double ratios[6] = {1, 10, 100, 1e3, 1e4, 3e4};
    char fig[NF_PATH_MAX];
    for (int k = 0; k < 4 && rc >= 0; k++) {
        if (snprintf(fig, sizeof fig, "%s/%s", t.out.stage, names[k]) >=
            (int)sizeof fig) {
            rc = nf_error(NF_EINVAL, "--out '%s': path too long", dir);
            break;
        }
        rc = k == 0   ? nf_figure_network(&t.critical, t.s, &t.r, 1, fig)
             : k == 1 ? nf_figure_network(&t.critical, t.s, &t.r, 0, fig)
             : k == 2 ? nf_figure_loading(&t.notched, &t.unnotched, &t.r, fig)
                      : nf_figure_strand_laws(t.s, ratios, 6, fig);
    }
    if (rc >= 0) rc = nf_io_set_commit(&t.out, "results.json");
    if (rc < 0) {
        code = fail(rc);
        goto done;
    }
    nf_strand_get_info(t.s, &info);
    print_summary(&t.c, &info, &t.r, dir);
    printf("figures: %s/{network_tip,network,loading,strand_laws}.{png,svg}\n", dir);
    code = EXIT_RESULT;
done:
    code = test_close(&t, code);
    return code;
}

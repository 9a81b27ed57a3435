/* cmd_export.c - netfrac export-lammps: the network at h_c as LAMMPS data, bond
 * table and input. */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "netfrac/config.h"
#include "netfrac/io.h"
#include "netfrac/lammps.h"
#include "netfrac/puretest.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"
#include "netfrac/version.h"

#include "args.h"
#include "commands.h"
#include "runtest.h"

/* export-lammps --table-points */
#define MIN_TABLE_POINTS 10LL
#define MAX_TABLE_POINTS 10000000LL

static const char usage_export_lammps[] =
    "usage: netfrac export-lammps [CASE.ini] [--set section.key=value ...] [--out DIR]\n"
    "                             [--affine] [--table-points N]\n"
    "\n"
    "Runs the case to the critical height h_c and exports the notched network at\n"
    "h_c for LAMMPS: DIR/network.data (atom_style bond; atom types 1 free,\n"
    "2 bottom, 3 top, 4 sides), DIR/strand.table (bond_style table, one section\n"
    "per strand type, the force as -dE/dr) and DIR/in.minimize, which holds the\n"
    "grips, minimises and prints LAMMPS's energy next to netfrac's. Run it with\n"
    "`cd DIR && lmp -in in.minimize`.\n"
    "\n"
    "  --set section.key=value   override one key (repeatable)\n"
    "  --out DIR                 output directory (default: lammps; created)\n"
    "  --affine                  start LAMMPS from the affine stretch of the\n"
    "                            reference to h_c instead of netfrac's equilibrium\n"
    "  --table-points N          rows of each bond table (default 5000,\n"
    "                            10 <= N <= 10000000)\n"
    "  -h, --help                this help\n";

int cmd_export_lammps(int argc, char **argv) {
    nf_lammps_options o;
    nf_lammps_options_default(&o);
    long long table_points = o.table_points;
    const char *dir = "out";
    /* this command's own options first, wherever they stand; the rest as for run */
    const cli_opt own_opts[] = {CLI_OPT_FLAG("--affine", &o.affine_start),
                                CLI_OPT_INT("--table-points", &table_points,
                                            MIN_TABLE_POINTS, MAX_TABLE_POINTS,
                                            "--table-points needs a number"),
                                CLI_OPT_END};
    const cli_spec own_spec = {"export-lammps", usage_export_lammps, own_opts, 0,
                               CLI_TAKE};
    const cli_opt opts[] = {CLI_OPT_SET, CLI_OPT_OUT(&dir), CLI_OPT_END};
    const cli_spec spec = {"export-lammps", usage_export_lammps, opts, 1, CLI_CASE};
    cli_args own;
    test_run t = {0};
    int code = EXIT_RESULT;
    if (!cli_parse(&own_spec, argc, argv, &own, &code) ||
        !cli_parse(&spec, own.n_rest, own.rest, &t.a, &code))
        goto done;
    o.table_points = table_points;
    int out_given = 0; /* an argument that starts with --out */
    for (int i = 0; i < own.n_rest; i++)
        if (!strncmp(own.rest[i], "--out", 5)) out_given = 1;
    if (!out_given) dir = "lammps";
    int rc = test_open(&t);
    if (rc >= 0) rc = nf_io_set_claim(&t.out, dir, "export-lammps");
    if (rc < 0) {
        code = fail(rc);
        goto done;
    }
    code = run_critical("export-lammps", &t.c, t.s, &t.r, NULL, NULL, &t.critical);
    if (code) goto done;
    o.U_ref = nf_lammps_state_energy(&t.critical, t.s);
    rc = nf_lammps_export(dir, &t.critical, t.s, &o, t.c.name);
    if (rc < 0) {
        code = fail(rc);
        goto done;
    }
    int64_t bonds = 0;
    for (int64_t k = 0; k < t.critical.net->n_strands; k++)
        bonds += !t.critical.net->broken[k];
    printf("netfrac %s: case '%s': the notched sample at h_c = %.8g h0 for LAMMPS\n",
           NF_VERSION, t.c.name, t.r.h_c_over_h0);
    printf("  atoms, bonds       %lld, %lld\n", (long long)t.critical.net->n_nodes,
           (long long)bonds);
    printf("  netfrac energy     %.15g  [force*length]\n", o.U_ref);
    printf("  start              %s\n",
           o.affine_start ? "affine stretch of the reference" : "netfrac's equilibrium");
    printf("outputs: %s/network.data, %s/strand.table, %s/in.minimize\n", dir, dir, dir);
    printf("run: cd %s && lmp -in in.minimize\n", dir);
    code = EXIT_RESULT;
done:
    code = test_close(&t, code);
    cli_args_free(&own);
    return code;
}

/* cmd_strand.c - netfrac strand: the case's strand law as CSV on stdout. */
#include <stdint.h>
#include <stdio.h>

#include "netfrac/config.h"
#include "netfrac/io.h"
#include "netfrac/strand.h"

#include "args.h"
#include "commands.h"

#define DEFAULT_POINTS 201
/* strand --points: at most a million rows (a ~50 MB CSV) */
#define MAX_POINTS 1000000LL

static const char usage_strand[] =
    "usage: netfrac strand [CASE.ini] [--set section.key=value ...] [--points N]\n"
    "\n"
    "Prints the strand law of the case as CSV with columns L,f,k,u (length, force,\n"
    "stiffness df/dL, energy from L0) and N rows (default 201) evenly spaced from\n"
    "L0 (stress-free) or just above 0 (prestressed) to the rupture length L_f.\n"
    "\n"
    "  --set section.key=value   override one key (repeatable)\n"
    "  --points N                number of rows, 2 <= N <= 1000000\n"
    "  -h, --help                this help\n";

int cmd_strand(int argc, char **argv) {
    long long points = DEFAULT_POINTS;
    const cli_opt opts[] = {
        CLI_OPT_SET,
        CLI_OPT_INT("--points", &points, 2, MAX_POINTS, "option '%s' needs a number"),
        CLI_OPT_END};
    const cli_spec spec = {"strand", usage_strand, opts, 1, CLI_CASE};
    cli_args a;
    nf_case c;
    nf_strand *s = NULL;
    int code = EXIT_RESULT;
    if (cli_parse(&spec, argc, argv, &a, &code)) {
        int rc = load_case(a.pos[0], &a, &c);
        if (rc >= 0) rc = make_strand(&c, &s);
        if (rc >= 0) rc = nf_io_write_strand_csv(s, (int64_t)points, stdout);
        code = rc < 0 ? fail(rc) : EXIT_RESULT;
    }
    nf_strand_destroy(&s);
    cli_args_free(&a);
    return code;
}

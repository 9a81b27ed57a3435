/* cmd_keys.c - netfrac keys: every key of a case file, or every field of the
 * results. */
#include <stdio.h>

#include "netfrac/config.h"
#include "netfrac/results.h"

#include "args.h"
#include "commands.h"

static const char usage_keys[] =
    "usage: netfrac keys [--results]\n"
    "\n"
    "Lists every key of a case file: section.key, type, default, unit, allowed\n"
    "values and meaning.\n"
    "\n"
    "  --results   list instead the fields of the results: results.json's\n"
    "              \"results\" (netfrac run), its solver counters, and the columns\n"
    "              of a sweep's results.jsonl / results.csv, each with its type,\n"
    "              unit, meaning and where it is taken from (Markdown tables, as\n"
    "              in doc/usage.md)\n";

int cmd_keys(int argc, char **argv) {
    int results = 0;
    const cli_opt opts[] = {CLI_OPT_FLAG("--results", &results), CLI_OPT_END};
    const cli_spec spec = {"keys", usage_keys, opts, 0, CLI_CASE};
    cli_args a;
    int code = EXIT_RESULT;
    if (cli_parse(&spec, argc, argv, &a, &code)) {
        if (results)
            nf_results_print(stdout);
        else
            nf_case_print_keys(stdout);
    }
    cli_args_free(&a);
    return code;
}

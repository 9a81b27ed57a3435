/* main.c - the netfrac program: argv -> the command's function -> exit code.
 *
 * The commands are the table below, one function each (commands.h), each in
 * its own file (cmd_*.c) over the parser and helpers of args.h. Only the cli/
 * files print to the terminal or decide the exit code (args.h lists the
 * codes).
 */
#include <stdio.h>
#include <string.h>

#include "netfrac/petsc_backend.h"
#include "netfrac/version.h"

#include "args.h"
#include "commands.h"

typedef struct command {
    const char *name;
    int (*run)(int argc, char **argv); /* the arguments after the name */
    const char *synopsis;              /* its arguments, in the command list */
    const char *summary;               /* what it does (a second line after '\n') */
    int mpi;                           /* it spreads over MPI ranks */
} command;

/* The commands, in the order of `netfrac --help`. */
static const command commands[] = {
    {"run", cmd_run, "[CASE.ini] [--set section.key=value ...] [--out DIR] [--resume]",
     "run the test; results in DIR (default: out)", 1},
    {"strand", cmd_strand, "[CASE.ini] [--set section.key=value ...] [--points N]",
     "tabulate the strand law as CSV (L,f,k,u) on stdout", 0},
    {"decay", cmd_decay, "[CASE.ini] [--set section.key=value ...] [--out DIR]",
     "post-rupture force decay: local vs nonlocal energy", 0},
    {"sweep", cmd_sweep, "SWEEP.ini [--out DIR] [--jobs N]",
     "run many cases in parallel; results.csv/.jsonl; resumable", 0},
    {"converge", cmd_converge, "[CASE.ini] [--set ...] [--out DIR] [--from N] [--to N]",
     "alpha at doubling sizes and its large-sample limit +- error", 0},
    {"fit", cmd_fit, "RESULTS [--json] [--plots DIR]",
     "fit alpha of gamma0/M = alpha f_f L_f per lattice", 0},
    {"figures", cmd_figures, "[CASE.ini] [--set ...] [--out DIR]",
     "run the case and draw its figures (PNG, SVG)", 0},
    {"export-lammps", cmd_export_lammps, "[CASE.ini] [--set ...] [--out DIR]",
     "the network at h_c as LAMMPS data, bond table, input", 0},
    {"fit-strand", cmd_fit_strand, "CASE.ini [--fit-L0] [--out DIR]",
     "fit m-FJC K1, K2, Lx to the case's measured strand table", 0},
    {"identify", cmd_identify,
     "CASE.ini CURVE.csv [--w0 W0] [--check-sample] [--out DIR]",
     "the strand law from a measured un-notched pure-shear curve", 0},
    {"predict", cmd_predict, "[CASE.ini] [--simulate] [--table] [--out DIR]",
     "gamma0 by the scaling law (measured alpha) and Lake-Thomas", 0},
    {"keys", cmd_keys, "[--results]",
     "list every case-file key with default, unit and range\n"
     "(--results: every field of the results)",
     0},
};
enum { N_COMMANDS = sizeof commands / sizeof *commands };

static const command *find_command(const char *name) {
    for (int i = 0; i < N_COMMANDS; i++)
        if (!strcmp(commands[i].name, name)) return &commands[i];
    return NULL;
}

/* `netfrac --help`: the command list from the table, the summary in column
 * 20 (beside a short synopsis, else below it). */
static void print_usage(FILE *fp) {
    enum { SUMMARY_COLUMN = 20 };
    fputs("usage: netfrac COMMAND [ARGS]\n"
          "\n"
          "Simulates the pure-shear fracture test on a network of nonlinear strands and\n"
          "reports the intrinsic fracture energy gamma0, gamma0/M and alpha = "
          "gamma0/(M f_f L_f).\n"
          "\n"
          "commands:\n",
          fp);
    for (int i = 0; i < N_COMMANDS; i++) {
        const command *c = &commands[i];
        int n = fprintf(fp, "  %s %s", c->name, c->synopsis);
        const char *line = c->summary;
        if (n < 0 || n > SUMMARY_COLUMN - 2) fputc('\n', fp), n = 0;
        while (*line) {
            size_t len = strcspn(line, "\n");
            fprintf(fp, "%*s%.*s\n", SUMMARY_COLUMN - n, "", (int)len, line);
            line += len + (line[len] == '\n');
            n = 0;
        }
    }
    fputs(
        "\n"
        "options:\n"
        "  -h, --help        this help (netfrac COMMAND --help: help on COMMAND)\n"
        "  --version         print the version\n"
        "\n"
        "Without CASE.ini the built-in default case is used (see examples/default.ini).\n"
        "Exit codes: 0 result, 1 error, 2 invalid input or usage, 3 no answer,\n"
        "4 a sweep completed but some of its cases failed, 130/143 a run interrupted\n"
        "by SIGINT/SIGTERM (its checkpoint written: continue with run --resume).\n",
        fp);
}

int main(int argc, char **argv) {
    int code;
    nf_petsc_take_options(&argc, argv); /* -ksp_*, -pc_*, -mat_*, ... for PETSc */
    if (argc < 2) {
        print_usage(stderr);
        return EXIT_USAGE;
    }
    const char *name = argv[1];
    const command *cmd = find_command(name);
    if (!strcmp(name, "-h") || !strcmp(name, "--help") || !strcmp(name, "help")) {
        print_usage(stdout);
        code = EXIT_RESULT;
    } else if (!strcmp(name, "--version") || !strcmp(name, "-V")) {
        printf("netfrac %s\n", NF_VERSION);
        code = EXIT_RESULT;
    } else if (nf_petsc_size() > 1 && !(cmd && cmd->mpi)) {
        /* every rank would write the same files */
        if (nf_petsc_rank() == 0)
            fprintf(stderr,
                    "netfrac: '%s' runs in one process; of the commands only 'run' "
                    "spreads over MPI ranks (solver.backend = petsc)\n",
                    name);
        code = EXIT_USAGE;
    } else if (!cmd) {
        fprintf(stderr, "netfrac: unknown command '%s'\nTry 'netfrac --help'.\n", name);
        return EXIT_USAGE;
    } else {
        code = cmd->run(argc - 2, argv + 2);
    }
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "netfrac: error: cannot write to standard output\n");
        if (code == EXIT_RESULT) code = EXIT_ERROR;
    }
    nf_petsc_finalize();
    return code;
}

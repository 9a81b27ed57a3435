/* args.h - what the commands of the netfrac program share (private to cli/):
 * the exit codes, the one argument parser, the messages of a refused input
 * or a failed call, and the steps every command that takes a case makes.
 *
 * Exit codes: 0 a result (files written), 1 an error that is not the input's
 * fault (I/O, memory, solver, bug), 2 invalid input or usage, 3 the test ran
 * but gave no answer (no rupture, divergence, no stable minimum; nothing
 * written), 4 a sweep completed but some of its cases failed (recorded with
 * their reasons), 130 / 143 `run` interrupted by SIGINT / SIGTERM (128 + the
 * signal) after writing its checkpoint. Errors print one line
 * "netfrac: error: <message>" to stderr.
 */
#ifndef NETFRAC_CLI_ARGS_H
#define NETFRAC_CLI_ARGS_H

#include "netfrac/config.h"
#include "netfrac/io.h"
#include "netfrac/strand.h"

enum {
    EXIT_RESULT = 0,
    EXIT_ERROR = 1,
    EXIT_USAGE = 2,
    EXIT_NO_ANSWER = 3,
    EXIT_CASES_FAILED = 4 /* sweep: completed, but some cases failed */
};                        /* and 128 + signal: run interrupted (checkpoint written) */

/* ---- the argument parser ------------------------------------------------- */

typedef enum cli_opt_kind {
    CLI_FLAG, /* --name: *flag = 1 */
    CLI_TEXT, /* --name V or --name=V: *text = V (an empty V is refused) */
    CLI_SET,  /* --set section.key=value: appended to cli_args.sets */
    CLI_INT   /* --name N: *num = N, an integer in [lo, hi] */
} cli_opt_kind;

/* One option of a command. A table of them ends with {NULL}. */
typedef struct cli_opt {
    const char *name; /* "--out" */
    cli_opt_kind kind;
    const char **text; /* CLI_TEXT */
    int *flag;         /* CLI_FLAG */
    long long *num;    /* CLI_INT, in [lo, hi] */
    long long lo, hi;
    /* the usage error of a value that is missing: a printf format, %s the
       option as typed; NULL: "option '%s' needs a value" */
    const char *needs;
} cli_opt;

#define CLI_OPT_SET                                                                      \
    { "--set", CLI_SET, NULL, NULL, NULL, 0, 0, NULL }
#define CLI_OPT_FLAG(name, flag)                                                         \
    { name, CLI_FLAG, NULL, flag, NULL, 0, 0, NULL }
#define CLI_OPT_TEXT(name, text, needs)                                                  \
    { name, CLI_TEXT, text, NULL, NULL, 0, 0, needs }
#define CLI_OPT_INT(name, num, lo, hi, needs)                                            \
    { name, CLI_INT, NULL, NULL, num, lo, hi, needs }
#define CLI_OPT_END                                                                      \
    { NULL, CLI_FLAG, NULL, NULL, NULL, 0, 0, NULL }
/* --out DIR of the commands that take a case and write a folder */
#define CLI_OPT_OUT(dir) CLI_OPT_TEXT("--out", dir, "option '%s' needs a directory")

/* How a command reads its arguments. The commands keep the conventions they
 * had, so that their messages stay as they were:
 *   run, strand, decay, figures, export-lammps, keys: CLI_CASE
 *   sweep, fit: CLI_HELP_AT_ONCE
 *   fit-strand, identify, predict: CLI_STRICT */
enum {
    CLI_HELP_AT_ONCE = 1, /* -h / --help prints the usage at once, the rest unread */
    CLI_DASHDASH = 2,     /* "--" ends the options (else it is an unknown one) */
    CLI_UNKNOWN_FOR = 4,  /* "unknown option 'X' for 'netfrac CMD'" */
    /* "--flag=V" is refused (takes no value); an empty value is refused as a
       missing one, the message naming the option, not what was typed */
    CLI_STRICT = 8,
    /* only the command's own options are taken, the other arguments (-h,
       --help, "--" among them) left in cli_args.rest, in order, for another
       parse; nothing is printed but the errors of the options taken */
    CLI_TAKE = 16,
    CLI_CASE = CLI_DASHDASH | CLI_UNKNOWN_FOR /* the commands that take a case */
};

typedef struct cli_spec {
    const char *cmd;     /* "run": named in the messages */
    const char *usage;   /* printed on -h / --help */
    const cli_opt *opts; /* the options, ending with CLI_OPT_END */
    int max_pos;         /* positional arguments taken, at most 2 */
    unsigned style;      /* CLI_* above */
} cli_spec;

typedef struct cli_args {
    const char *pos[2]; /* the positional arguments, NULL past n_pos */
    int n_pos;
    const char **sets; /* the --set values in order, size n_sets */
    int n_sets;
    char **rest; /* CLI_TAKE: the arguments not taken, size n_rest */
    int n_rest;
    int help; /* -h / --help was given */
} cli_args;

/* Parse argv[0..argc) (the arguments after the command name) by spec into a
 * (allocated: free with cli_args_free, whatever this returns). Returns 1 when
 * the command goes on; 0 when it ends with *code: a usage error (printed, 2),
 * out of memory (1), or the usage printed for -h / --help (0). */
int cli_parse(const cli_spec *spec, int argc, char **argv, cli_args *a, int *code);
void cli_args_free(cli_args *a);

/* ---- messages ------------------------------------------------------------ */

/* "netfrac: <message>" and "Try 'netfrac CMD --help'." on stderr; returns 2. */
__attribute__((format(printf, 2, 3))) int usage_error(const char *cmd, const char *fmt,
                                                      ...);
/* The integer text of option name in [lo, hi] (decimal digits, an optional
 * '-', no overflow): 0 and *v set, or the usage error naming both. */
int int_opt(const char *cmd, const char *name, const char *text, long long lo,
            long long hi, long long *v);
/* A positive finite number from option name (text NULL: *v unchanged): 0, or
 * the usage error. */
int number_opt(const char *cmd, const char *name, const char *text, double *v);
/* Print the recorded error of status rc; returns its exit code (2 for
 * NF_EINVAL, else 1). */
int fail(int rc);
/* "netfrac: error: out of memory"; returns 1. */
int out_of_memory(void);

/* ---- a case and its strand ----------------------------------------------- */

/* Defaults, then the case file path (NULL: the built-in case), then the
 * overrides of a in order; validated. */
int load_case(const char *path, const cli_args *a, nf_case *c);
/* The case's strand, and its L0 as the lattice spacing. */
int make_strand(nf_case *c, nf_strand **s);

/* ---- the output folder --------------------------------------------------- */

/* End the use of an output folder: a command that ended without its result
 * (no answer, an error) removes the previous run's set, so that no earlier
 * results.json stands for it; refused input (2) leaves it; one stopped by
 * SIGINT / SIGTERM (130 / 143) leaves the previous set whole beside its
 * checkpoint. Returns the exit code. */
int end_out(nf_io_set *out, int code);

#endif

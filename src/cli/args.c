/* args.c - the argument parser and the helpers every command shares (args.h). */
#include "args.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "netfrac/status.h"

int usage_error(const char *cmd, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "netfrac: ");
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\nTry 'netfrac %s%s--help'.\n", cmd ? cmd : "", cmd ? " " : "");
    return EXIT_USAGE;
}

int int_opt(const char *cmd, const char *name, const char *text, long long lo,
            long long hi, long long *v) {
    char *end;
    errno = 0;
    long long n = strtoll(text, &end, 10);
    /* digits only, with an optional '-': strtoll also skips leading blanks and
       takes a '+' (' 5', '+5' were accepted) */
    int plain = text[0] == '-' ? text[1] >= '0' && text[1] <= '9'
                               : text[0] >= '0' && text[0] <= '9';
    if (!plain || *end || errno == ERANGE || n < lo || n > hi)
        return usage_error(cmd, "%s '%s': expected an integer in [%lld, %lld]", name,
                           text, lo, hi);
    *v = n;
    return 0;
}

int number_opt(const char *cmd, const char *name, const char *text, double *v) {
    char *end;
    if (!text) return 0;
    *v = strtod(text, &end);
    if (end == text || *end || !isfinite(*v) || !(*v > 0))
        return usage_error(cmd, "%s '%s': expected a positive number", name, text);
    return 0;
}

int fail(int rc) {
    const char *msg = nf_error_message();
    fprintf(stderr, "netfrac: error: %s\n", msg[0] ? msg : nf_status_name(rc));
    return rc == NF_EINVAL ? EXIT_USAGE : EXIT_ERROR;
}

int out_of_memory(void) {
    fprintf(stderr, "netfrac: error: out of memory\n");
    return EXIT_ERROR;
}

/* ---- the parser ------------------------------------------------------------ */

/* arg is the option name alone or "name=V": the end of the name in arg, else NULL. */
static const char *after_name(const char *name, const char *arg) {
    size_t n = strlen(name);
    if (strncmp(arg, name, n) != 0 || (arg[n] != '\0' && arg[n] != '=')) return NULL;
    return arg + n;
}

/* argv[*i], an option: 1 taken (a value "--name V" advances *i), 0 not one of
 * the command's, -1 refused (*code: the usage error, printed). */
static int take_option(const cli_spec *sp, int argc, char **argv, int *i, cli_args *a,
                       int *code) {
    const int strict = (sp->style & CLI_STRICT) != 0;
    const char *arg = argv[*i];
    for (const cli_opt *o = sp->opts; o && o->name; o++) {
        const char *end = after_name(o->name, arg);
        if (!end) continue;
        if (o->kind == CLI_FLAG) {
            if (*end == '\0') {
                *o->flag = 1;
                return 1;
            }
            if (!strict) continue; /* "--flag=V" is no option of the command */
            *code = usage_error(sp->cmd, "option '%s' takes no value", o->name);
            return -1;
        }
        const char *v = *end == '=' ? end + 1 : *i + 1 < argc ? argv[++*i] : NULL;
        if (!v || (!v[0] && (strict || o->kind == CLI_TEXT))) {
            *code =
                usage_error(sp->cmd, o->needs ? o->needs : "option '%s' needs a value",
                            strict ? o->name : arg);
            return -1;
        }
        if (o->kind == CLI_SET) {
            a->sets[a->n_sets++] = v;
        } else if (o->kind == CLI_TEXT) {
            *o->text = v;
        } else if ((*code = int_opt(sp->cmd, o->name, v, o->lo, o->hi, o->num))) {
            return -1;
        }
        return 1;
    }
    return 0;
}

int cli_parse(const cli_spec *sp, int argc, char **argv, cli_args *a, int *code) {
    const int take = (sp->style & CLI_TAKE) != 0;
    int only_positional = 0;
    size_t n = (size_t)(argc > 0 ? argc : 1);
    memset(a, 0, sizeof *a);
    a->sets = malloc(sizeof *a->sets * n);
    a->rest = malloc(sizeof *a->rest * n);
    if (!a->sets || !a->rest) {
        *code = out_of_memory();
        return 0;
    }
    for (int i = 0; i < argc; i++) {
        const char *arg = argv[i];
        if (!only_positional && arg[0] == '-' && arg[1] != '\0') {
            if (!take && (sp->style & CLI_DASHDASH) && !strcmp(arg, "--")) {
                only_positional = 1;
                continue;
            }
            if (!take && (!strcmp(arg, "-h") || !strcmp(arg, "--help"))) {
                if (sp->style & CLI_HELP_AT_ONCE) {
                    fputs(sp->usage, stdout);
                    *code = EXIT_RESULT;
                    return 0;
                }
                a->help = 1;
                continue;
            }
            int taken = take_option(sp, argc, argv, &i, a, code);
            if (taken < 0) return 0;
            if (taken) continue;
            if (!take) {
                *code = usage_error(sp->cmd,
                                    sp->style & CLI_UNKNOWN_FOR
                                        ? "unknown option '%s' for 'netfrac %s'"
                                        : "unknown option '%s'",
                                    arg, sp->cmd);
                return 0;
            }
        }
        if (take) {
            a->rest[a->n_rest++] = argv[i];
        } else if (a->n_pos >= sp->max_pos) {
            *code = usage_error(sp->cmd, "unexpected argument '%s'", arg);
            return 0;
        } else {
            a->pos[a->n_pos++] = arg;
        }
    }
    if (a->help && !take) {
        fputs(sp->usage, stdout);
        *code = EXIT_RESULT;
        return 0;
    }
    return 1;
}

void cli_args_free(cli_args *a) {
    free(a->sets);
    free(a->rest);
    a->sets = NULL;
    a->rest = NULL;
}

/* ---- a case and its strand ------------------------------------------------- */

int load_case(const char *path, const cli_args *a, nf_case *c) {
    nf_case_default(c);
    if (path) NF_TRY(nf_case_read_file(c, path));
    for (int i = 0; i < a->n_sets; i++)
        NF_TRY(nf_case_set(c, a->sets[i]));
    return nf_case_validate(c);
}

int make_strand(nf_case *c, nf_strand **s) {
    nf_strand_params sp;
    nf_strand_info info;
    nf_case_strand_params(c, &sp);
    NF_TRY(nf_strand_create(&sp, s));
    nf_strand_get_info(*s, &info);
    c->lattice.L0 = info.L0; /* the lattice spacing is the strand's L0 */
    return NF_OK;
}

/* ---- the output folder ----------------------------------------------------- */

int end_out(nf_io_set *out, int code) {
    int keep = code == EXIT_RESULT || code == EXIT_USAGE || code == 128 + SIGINT ||
               code == 128 + SIGTERM;
    int rc = nf_io_set_end(out, keep);
    if (rc < 0 && code == EXIT_RESULT) return fail(rc);
    if (rc < 0) fprintf(stderr, "netfrac: error: %s\n", nf_error_message());
    return code;
}

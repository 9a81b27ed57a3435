/* cmd_converge.c - netfrac converge: alpha at doubling sample sizes with the
 * coarse-grained layout, until it stops changing, and its large-sample limit
 * with an error bar (converge.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "netfrac/converge.h"
#include "netfrac/io.h"
#include "netfrac/petsc_backend.h"
#include "netfrac/results.h"
#include "netfrac/status.h"
#include "netfrac/version.h"

#include "args.h"
#include "commands.h"
#include "runtest.h"

static const char usage_converge[] =
    "usage: netfrac converge [CASE.ini] [--set section.key=value ...] [--out DIR]\n"
    "                        [--from N] [--to N] [--tol T] [--no-layout-check]\n"
    "                        [--resume]\n"
    "\n"
    "Runs the case with network.coarse = auto at network.layers = N, 2N, 4N, ...\n"
    "(N = --from) until each of the last two doublings changed alpha by at most\n"
    "T of its value, or until the next size would pass --to; then the largest\n"
    "size once more with its coarse layout twice as wide (fine radius and level\n"
    "width doubled, the bands as used), whose change of alpha is the layout's\n"
    "error. From the last three sizes it extrapolates alpha to the large\n"
    "sample: Richardson in 1/h0 with the order fitted to the data when each\n"
    "change is at most 3/4 of the one before and of the same sign, else the\n"
    "largest size's value. The error bar is the larger of the extrapolation's\n"
    "correction and the last change (for changes shrinking more slowly, what\n"
    "their geometric series still holds), plus the layout's error.\n"
    "\n"
    "Writes DIR/converge.json (every size, the limit alpha_limit +-\n"
    "alpha_limit_err, the model, whether it converged, the case),\n"
    "DIR/converge.csv, DIR/converge.png and .svg (alpha against 1/h0), and each\n"
    "size's run in DIR/layers_N/ (the layout check: DIR/layers_N_wide/) as\n"
    "`netfrac run` writes it.\n"
    "\n"
    "  --set section.key=value   override one key (repeatable); network.layers and\n"
    "                            network.coarse are set by converge\n"
    "  --out DIR                 output directory (default: converge; created)\n"
    "  --from N                  first size in layers (default 40, >= 8)\n"
    "  --to N                    largest size in layers (default 2560, <= 65536)\n"
    "  --tol T                   relative change of alpha over a doubling that\n"
    "                            counts as converged (default 0.005)\n"
    "  --no-layout-check         leave the layout check out (its error is then\n"
    "                            not in the error bar: layout_err null)\n"
    "  --resume                  take the sizes already in DIR whose case.ini is\n"
    "                            this size's case from their results.json\n"
    "  -h, --help                this help\n"
    "\n"
    "Exit codes: 0 a result (converged or not: see \"converged\" in\n"
    "converge.json), 1 error, 2 invalid input, 3 a size gave no answer (the\n"
    "sizes before it stay in DIR/layers_N, for --resume).\n";

#define NF_CONVERGE_MAX_SIZES 14 /* 8 * 2^13 = 65536 layers */

typedef struct converge_job {
    const char *dir;
    int resume;
    const cli_args *a;
    nf_case base;        /* the case as given (echoed in converge.json) */
    nf_converge_study s; /* the sizes and their limit */
} converge_job;

/* The case of one run: the given case and --set keys, then converge's own. */
static int size_case(const converge_job *j, long long layers,
                     const nf_converge_size *wide, nf_case *c) {
    char extra[6][96];
    int n = 0;
    snprintf(extra[n++], sizeof extra[0], "network.coarse=auto");
    snprintf(extra[n++], sizeof extra[0], "network.layers=%lld", layers);
    if (wide) { /* the layout that size used, twice as wide */
        snprintf(extra[n++], sizeof extra[0], "network.coarse_fine_radius=%.17g",
                 2.0 * nf_converge_field(wide, NF_RESULT_COARSE_FINE_RADIUS));
        snprintf(extra[n++], sizeof extra[0], "network.coarse_level_width=%.17g",
                 2.0 * nf_converge_field(wide, NF_RESULT_COARSE_LEVEL_WIDTH));
        snprintf(extra[n++], sizeof extra[0], "network.coarse_band_along=%.17g",
                 nf_converge_field(wide, NF_RESULT_COARSE_BAND_ALONG));
        snprintf(extra[n++], sizeof extra[0], "network.coarse_band_across=%.17g",
                 nf_converge_field(wide, NF_RESULT_COARSE_BAND_ACROSS));
    }
    const char **sets = malloc(sizeof *sets * (size_t)(j->a->n_sets + n));
    if (!sets) return nf_error(NF_ENOMEM, "converge: out of memory");
    for (int i = 0; i < j->a->n_sets; i++)
        sets[i] = j->a->sets[i];
    for (int i = 0; i < n; i++)
        sets[j->a->n_sets + i] = extra[i];
    cli_args b = *j->a;
    b.sets = sets, b.n_sets = j->a->n_sets + n;
    int rc = load_case(j->a->pos[0], &b, c);
    free(sets);
    return rc;
}

/* One size: its case, its run (or, with --resume, its earlier one), its
 * files in z->dir. Returns 0 or an exit code. */
static int run_size(converge_job *j, nf_converge_size *z, const nf_converge_size *wide) {
    nf_case c;
    nf_strand *s = NULL;
    nf_puretest_result r;
    nf_curve notched = {0}, unnotched = {0};
    int rc = size_case(j, z->layers, wide, &c), code = EXIT_RESULT;
    if (rc < 0) return fail(rc);
    if (j->resume && nf_converge_read_back(z, &c)) {
        fprintf(stderr, "netfrac converge: %lld layers%s: taken from %s\n", z->layers,
                wide ? " (layout twice as wide)" : "", z->dir);
        return EXIT_RESULT;
    }
    if ((rc = make_strand(&c, &s)) < 0) return fail(rc);
    code = run_test(&c, s, &r, c.write_curves ? &notched : NULL,
                    c.write_curves ? &unnotched : NULL, NULL, NULL);
    if (code == EXIT_RESULT && r.outcome != NF_OUTCOME_RUPTURE) {
        /* a prestressed sample broken at h0: no alpha to converge */
        fprintf(stderr, "netfrac converge: %lld layers%s: %s: %s\n", z->layers,
                wide ? " (layout twice as wide)" : "", nf_outcome_name(r.outcome),
                r.message);
        code = EXIT_NO_ANSWER;
    }
    if (code == EXIT_RESULT) {
        rc = nf_io_write_run(z->dir, &c, s, &r, c.write_curves ? &notched : NULL,
                             c.write_curves ? &unnotched : NULL, NULL);
        if (rc >= 0) rc = nf_converge_keep(z, &c, &r);
        if (rc < 0) code = fail(rc);
    }
    nf_curve_free(&notched);
    nf_curve_free(&unnotched);
    nf_strand_destroy(&s);
    return code;
}

/* The sizes, doubling from --from, until converged with three sizes or past
 * --to; then the layout check. Returns 0 or an exit code. */
static int run_sizes(converge_job *j) {
    int code = EXIT_RESULT;
    for (long long layers = j->s.from;
         layers <= j->s.to && j->s.n < NF_CONVERGE_MAX_SIZES; layers *= 2) {
        nf_converge_size *z = &j->s.size[j->s.n];
        memset(z, 0, sizeof *z);
        z->layers = layers;
        if (snprintf(z->dir, sizeof z->dir, "%s/layers_%lld", j->dir, layers) >=
            (int)sizeof z->dir)
            return fail(nf_error(NF_EINVAL, "--out '%s': the path is too long", j->dir));
        if ((code = run_size(j, z, NULL)) != EXIT_RESULT) return code;
        j->s.n++;
        if (nf_converge_update(&j->s) < 0) { /* a run's alpha or h0 not finite: a bug */
            fail(NF_EINTERNAL);
            return EXIT_ERROR;
        }
        fprintf(stderr, "netfrac converge: %lld layers: alpha %.6f", layers,
                nf_converge_field(z, NF_RESULT_ALPHA));
        if (j->s.n > 1)
            fprintf(stderr, " (%+.2f %% over the doubling)",
                    100.0 * j->s.limit.last_change);
        const double t = nf_converge_field(z, NF_RESULT_WALL_TIME_S);
        fprintf(stderr, ", %.0f nodes, %.0f factorisations, %.3g s",
                nf_converge_field(z, NF_RESULT_NODES),
                nf_converge_field(z, NF_RESULT_FACTORIZATIONS), t);
        if (j->s.limit.converged && j->s.n >= 3) {
            fputc('\n', stderr);
            break;
        }
        /* the next doubling's time, if it costs what the last one did more */
        const double t_prev =
            j->s.n > 1 ? nf_converge_field(&j->s.size[j->s.n - 2], NF_RESULT_WALL_TIME_S)
                       : NAN;
        if (2 * layers <= j->s.to && t_prev > 0 && t > 0)
            fprintf(stderr, "; next, %lld layers: about %.2g s", 2 * layers,
                    t * t / t_prev);
        fputc('\n', stderr);
    }
    if (j->s.layout_check && j->s.n > 0) {
        const nf_converge_size *big = &j->s.size[j->s.n - 1];
        j->s.layout.layers = big->layers;
        if (snprintf(j->s.layout.dir, sizeof j->s.layout.dir, "%s/layers_%lld_wide",
                     j->dir, big->layers) >= (int)sizeof j->s.layout.dir)
            return fail(nf_error(NF_EINVAL, "--out '%s': the path is too long", j->dir));
        code = run_size(j, &j->s.layout, big);
        if (code == EXIT_NO_ANSWER) { /* the sizes stand; the layout's error unknown */
            fprintf(stderr, "netfrac converge: the layout check gave no answer: "
                            "layout_err is null, not in the error bar\n");
            return EXIT_RESULT;
        }
        if (code != EXIT_RESULT) return code;
        j->s.have_layout = 1;
        j->s.layout_err = fabs(nf_converge_field(&j->s.layout, NF_RESULT_ALPHA) -
                               nf_converge_field(big, NF_RESULT_ALPHA));
        if (nf_converge_update(&j->s) < 0) { /* a run's alpha or h0 not finite: a bug */
            fail(NF_EINTERNAL);
            return EXIT_ERROR;
        }
    }
    return EXIT_RESULT;
}

int cmd_converge(int argc, char **argv) {
    const char *dir = "converge", *tol_text = NULL;
    long long from = 40, to = 2560;
    int no_layout_check = 0, resume = 0, code = EXIT_RESULT;
    const cli_opt opts[] = {CLI_OPT_SET,
                            CLI_OPT_OUT(&dir),
                            CLI_OPT_INT("--from", &from, 8, 65536, NULL),
                            CLI_OPT_INT("--to", &to, 8, 65536, NULL),
                            CLI_OPT_TEXT("--tol", &tol_text, NULL),
                            CLI_OPT_FLAG("--no-layout-check", &no_layout_check),
                            CLI_OPT_FLAG("--resume", &resume),
                            CLI_OPT_END};
    const cli_spec spec = {"converge", usage_converge, opts, 1, CLI_CASE};
    cli_args a;
    nf_io_set out = {0};
    converge_job *j = calloc(1, sizeof *j);
    if (!j) return out_of_memory();
    if (!cli_parse(&spec, argc, argv, &a, &code)) goto done;
    j->dir = dir, j->s.from = from, j->s.to = to, j->s.tol = 0.005, j->a = &a;
    j->s.layout_check = !no_layout_check, j->resume = resume;
    if ((code = number_opt("converge", "--tol", tol_text, &j->s.tol))) goto done;
    if (to < 4 * from) {
        code = usage_error("converge",
                           "--to %lld is below 4 x --from %lld: converging takes three "
                           "sizes at least (--from, twice, four times)",
                           to, from);
        goto done;
    }
    if (strlen(dir) > NF_PATH_MAX - 32) {
        code = usage_error("converge", "--out '%.40s...': the path is too long", dir);
        goto done;
    }
    if (!(j->s.tol < 1.0)) {
        code = usage_error("converge", "--tol %g: expected a relative change below 1",
                           j->s.tol);
        goto done;
    }
    int rc = load_case(a.pos[0], &a, &j->base);
    if (rc >= 0 && nf_petsc_size() > 1)
        rc = nf_error(NF_EINVAL,
                      "converge runs in one process (%d MPI ranks): run it "
                      "without mpirun",
                      nf_petsc_size());
    /* the first size's case, validated before anything is written (converge
       sets network.coarse and network.layers) */
    nf_case first;
    if (rc >= 0) rc = size_case(j, from, NULL, &first);
    if (rc >= 0) rc = nf_io_set_claim(&out, dir, "converge");
    if (rc < 0) {
        code = fail(rc);
        goto done;
    }
    if ((code = run_sizes(j)) != EXIT_RESULT) goto done;
    rc = nf_io_set_stage(&out);
    if (rc >= 0) rc = nf_converge_write(out.stage, &j->base, &j->s);
    if (rc >= 0) rc = nf_io_set_commit(&out, "converge.json");
    if (rc < 0) {
        code = fail(rc);
        goto done;
    }
    const nf_converge_limit *L = &j->s.limit;
    printf("netfrac %s: converge, %d sizes from %lld layers\n", NF_VERSION, j->s.n, from);
    for (int i = 0; i < j->s.n; i++)
        printf("  %6lld layers  alpha %.6f  h_c/h0 %.6f  %.0f nodes\n",
               j->s.size[i].layers, nf_converge_field(&j->s.size[i], NF_RESULT_ALPHA),
               nf_converge_field(&j->s.size[i], NF_RESULT_H_C_OVER_H0),
               nf_converge_field(&j->s.size[i], NF_RESULT_NODES));
    if (j->s.have_layout)
        printf("  layout twice as wide at %lld layers: alpha %.6f\n", j->s.layout.layers,
               nf_converge_field(&j->s.layout, NF_RESULT_ALPHA));
    printf("  alpha_limit        %.6f +- %.2g  (%s%s)\n", L->alpha_limit,
           L->alpha_limit_err, nf_converge_model_name(L->model),
           L->converged ? "" : "; NOT converged to --tol");
    printf("outputs: %s/converge.json, %s/converge.csv, %s/converge.png, "
           "%s/converge.svg\n",
           dir, dir, dir, dir);
    if (!L->converged)
        fprintf(stderr,
                "netfrac converge: not converged: the last two doublings changed alpha "
                "by %.2g %% and %.2g %%, --tol is %.2g %% for each: raise --to\n",
                100.0 * fabs(L->previous_change), 100.0 * fabs(L->last_change),
                100.0 * j->s.tol);
done:
    code = end_out(&out, code);
    cli_args_free(&a);
    nf_converge_study_free(&j->s);
    free(j);
    return code;
}

/* cmd_predict.c - netfrac predict: gamma0 by the scaling law (measured alpha)
 * and by Lake-Thomas, optionally with the simulation (predict.h). */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "netfrac/config.h"
#include "netfrac/io.h"
#include "netfrac/lattice.h"
#include "netfrac/predict.h"
#include "netfrac/puretest.h"
#include "netfrac/results.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"
#include "netfrac/version.h"

#include "args.h"
#include "commands.h"
#include "lab.h"

static const char usage_predict[] =
    "usage: netfrac predict [CASE.ini] [--set section.key=value ...] [--M M]\n"
    "                       [--simulate] [--out DIR] [--table]\n"
    "\n"
    "Predicts the intrinsic fracture energy of the case's network from its strand\n"
    "and lattice, side by side:\n"
    "  scaling law   gamma0 = alpha M f_f L_f, alpha of the lattice at the strand's\n"
    "                K2/K1 from netfrac's measured runs (interpolated in\n"
    "                log10 K2/K1; with its spread over sample sizes);\n"
    "  Lake-Thomas   gamma0_LT = M U_strand, U_strand = int_L0^L_f f dL.\n"
    "M is the lattice's closed form (spacing strand.L0) unless --M gives it (e.g.\n"
    "a measured areal density of chains). alpha was measured with\n"
    "L_f/L0 = 6 and Lx/L_f = 0.5; the output says where the strand differs.\n"
    "With --simulate the case's pure-shear test is also run (as netfrac run).\n"
    "Writes DIR/predict.json (every input, both predictions, the alpha used and\n"
    "its provenance, the simulation) and DIR/case.ini.\n"
    "\n"
    "  --set section.key=value   override one key (repeatable)\n"
    "  --M M                     strands crossing the crack plane per unit length\n"
    "                            (default: the lattice's closed form)\n"
    "  --simulate                also run the full pure-shear simulation\n"
    "  --table                   print the table of alpha with its provenance\n"
    "  --out DIR                 output directory (default: out; created)\n"
    "  -h, --help                this help\n"
    "\n"
    "Exit codes: 0 result, 1 error, 2 invalid input, 3 the simulation gave no answer.\n";

static void print_alpha_table(void) {
    int n;
    const nf_alpha_row *t = nf_predict_alpha_table(&n);
    printf("alpha = gamma0/(M f_f L_f) measured by netfrac (m-FJC, stress-free, L_f/L0 = "
           "%g, Lx/L_f = %g, angle 0)\n",
           NF_PREDICT_TABLE_STRETCH_F, NF_PREDICT_TABLE_LX_OVER_LF);
    printf("%-11s %8s %9s %9s %7s  %s\n", "lattice", "K2/K1", "alpha", "spread", "layers",
           "source");
    for (int i = 0; i < n; i++)
        printf("%-11s %8g %9.5f %9.5f %7lld  %s\n", nf_lattice_name(t[i].kind),
               t[i].K2_over_K1, t[i].alpha, t[i].spread, (long long)t[i].layers,
               t[i].source);
}

/* A prediction: the case, its strand, the two estimates, how the strand
 * differs from the conditions alpha was measured at, the simulation. */
typedef struct predict_job {
    nf_case c;
    nf_strand *law;
    nf_strand_info in;
    nf_prediction pr;
    double stretch_f, lx_ratio; /* L_f/L0, Lx/L_f (NAN: not m-FJC) */
    int differs;                /* outside the table's conditions */
    int simulate;               /* --simulate: res holds the run */
    nf_puretest_result res;
} predict_job;

/* The strand's L_f/L0 and Lx/L_f, and whether they, the reference state or
 * the angle differ from the conditions alpha was measured at. */
static void table_conditions(predict_job *p) {
    const nf_strand_info *in = &p->in;
    p->stretch_f = in->L_f / in->L0;
    p->lx_ratio = in->law == NF_LAW_MFJC ? in->Lx / in->L_f : NAN;
    p->differs = fabs(p->stretch_f / NF_PREDICT_TABLE_STRETCH_F - 1) > 0.05 ||
                 (in->law == NF_LAW_MFJC &&
                  fabs(p->lx_ratio / NF_PREDICT_TABLE_LX_OVER_LF - 1) > 0.05) ||
                 in->reference != NF_REF_STRESS_FREE ||
                 fmod(p->c.lattice.angle, 360) != 0;
}

/* predict.json: the case, derived quantities, the prediction, the
 * simulation; NULL on out of memory. */
static cJSON *predict_json(const predict_job *p) {
    const nf_prediction *pr = &p->pr;
    int oom = 0;
    cJSON *root = nf_io_json_document("predict", &p->c, &oom);
    if (!root) return NULL;
    nf_io_json_derived(root, p->law, &oom);
    nf_field_writer w = nf_fields_open(root, &nf_prediction_block, &oom);
#define F(id) NF_PREDICTION_##id
    nf_fields_str(&w, F(LATTICE), nf_lattice_name(p->c.lattice.kind));
    nf_fields_num(&w, F(M), pr->M);
    nf_fields_str(&w, F(M_SOURCE), pr->M_given ? "--M" : "lattice closed form");
    nf_fields_num(&w, F(K2_OVER_K1), pr->K2_over_K1);
    nf_fields_num(&w, F(ALPHA), pr->alpha);
    nf_fields_num(&w, F(ALPHA_SPREAD), pr->alpha_spread);
    nf_fields_str(&w, F(ALPHA_BASIS), nf_predict_basis_name(pr->basis));
    nf_fields_str(&w, F(ALPHA_SOURCE), "src/study/predict.c table; methods.md §8");
    nf_fields_num(&w, F(TABLE_STRETCH_F), NF_PREDICT_TABLE_STRETCH_F);
    nf_fields_num(&w, F(TABLE_LX_OVER_LF), NF_PREDICT_TABLE_LX_OVER_LF);
    nf_fields_num(&w, F(STRAND_STRETCH_F), p->stretch_f);
    nf_fields_num(&w, F(STRAND_LX_OVER_LF), p->lx_ratio);
    nf_fields_str(&w, F(OUTSIDE_TABLE_CONDITIONS), p->differs ? "true" : "false");
    nf_fields_num(&w, F(GAMMA0), pr->gamma0);
    nf_fields_num(&w, F(GAMMA0_LO), pr->gamma0_lo);
    nf_fields_num(&w, F(GAMMA0_HI), pr->gamma0_hi);
    nf_fields_num(&w, F(GAMMA0_LAKE_THOMAS), pr->gamma0_LT);
    nf_fields_num(&w, F(RATIO_TO_LAKE_THOMAS), pr->ratio_to_LT);
#undef F
    if (p->simulate) {
        /* the run's results (results.h), with the sample's layers */
        w = nf_fields_open(root, &nf_simulation_block, &oom);
#define F(id) NF_SIMULATION_##id
        static const int before[] = {F(GAMMA0), F(ALPHA), F(H_C_OVER_H0),
                                     F(LAKE_THOMAS_RATIO)};
        static const int after[] = {F(NODES), F(WALL_TIME_S), F(OUTCOME)};
        for (size_t k = 0; k < sizeof before / sizeof *before; k++)
            nf_fields_run(&w, before[k], &p->c, &p->res);
        nf_fields_int(&w, F(LAYERS), p->c.lattice.layers);
        for (size_t k = 0; k < sizeof after / sizeof *after; k++)
            nf_fields_run(&w, after[k], &p->c, &p->res);
        nf_fields_num(&w, F(GAMMA0_OVER_PREDICTED), p->res.gamma0 / pr->gamma0);
#undef F
    }
    if (oom) {
        cJSON_Delete(root);
        return NULL;
    }
    return root;
}

/* predict's summary on stdout; its files are in dir. */
static void print_predict(const predict_job *p, const char *dir) {
    const nf_prediction *pr = &p->pr;
    printf("netfrac %s predict: case '%s' (%s lattice, %s strand)\n", NF_VERSION,
           p->c.name, nf_lattice_name(p->c.lattice.kind), nf_case_law_name(p->in.law));
    printf("  f_f, L_f, L0       %.6g [force], %.6g, %.6g [length]\n", pr->f_f, pr->L_f,
           pr->L0);
    printf("  M                  %.6g  [1/length%s] (%s)\n", pr->M,
           nf_lattice_dim(p->c.lattice.kind) == 3 ? "^2" : "",
           pr->M_given ? "given by --M" : "the lattice's closed form at L0");
    printf("  U_strand           %.6g  [force*length]\n", pr->U_strand);
    if (isnan(pr->K2_over_K1))
        printf("  alpha              %.4g +- %.2g  (no K2/K1 for law = %s: the middle of "
               "the lattice's range over K2/K1 = 1..1e4)\n",
               pr->alpha, pr->alpha_spread, nf_case_law_name(p->in.law));
    else
        printf("  alpha              %.4g +- %.2g  (K2/K1 = %.4g, %s)\n", pr->alpha,
               pr->alpha_spread, pr->K2_over_K1,
               pr->basis == NF_ALPHA_NEAREST ? "outside 1..1e4: the nearest tabulated"
                                             : "interpolated in log10 K2/K1");
    printf(
        "  gamma0 scaling     %.6g  (%.6g .. %.6g)  = alpha M f_f L_f [force/length]\n",
        pr->gamma0, pr->gamma0_lo, pr->gamma0_hi);
    printf("  gamma0 Lake-Thomas %.6g  = M U_strand  [force/length]\n", pr->gamma0_LT);
    printf("  scaling / LT       %.4g\n", pr->ratio_to_LT);
    if (p->differs)
        printf("  note               alpha was measured at L_f/L0 = %g, Lx/L_f = %g, "
               "stress-free, angle 0; this strand has L_f/L0 = %.4g, Lx/L_f = %.4g, %s, "
               "angle %g: run --simulate to check\n",
               NF_PREDICT_TABLE_STRETCH_F, NF_PREDICT_TABLE_LX_OVER_LF, p->stretch_f,
               p->lx_ratio, nf_case_reference_name(p->in.reference), p->c.lattice.angle);
    if (p->simulate)
        printf(
            "  gamma0 simulated   %.6g  (alpha %.4g, h_c/h0 %.6g, %lld layers, %.3g s): "
            "%.4g x the scaling law\n",
            p->res.gamma0, p->res.alpha, p->res.h_c_over_h0,
            (long long)p->c.lattice.layers, p->res.wall_time_s,
            p->res.gamma0 / pr->gamma0);
    printf("outputs: %s/predict.json, %s/case.ini\n", dir, dir);
}

int cmd_predict(int argc, char **argv) {
    predict_job p = {0};
    int table = 0;
    const char *M_text = NULL, *dir = "out";
    const cli_opt opts[] = {CLI_OPT_SET,
                            CLI_OPT_TEXT("--out", &dir, NULL),
                            CLI_OPT_FLAG("--simulate", &p.simulate),
                            CLI_OPT_TEXT("--M", &M_text, NULL),
                            CLI_OPT_FLAG("--table", &table),
                            CLI_OPT_END};
    const cli_spec spec = {"predict", usage_predict, opts, 1, CLI_STRICT};
    lab_run l = {0};
    int code = EXIT_RESULT, rc = NF_OK;
    if (!cli_parse(&spec, argc, argv, &l.a, &code)) goto done;
    if (table) {
        print_alpha_table();
        goto done;
    }
    if ((rc = lab_load_case(l.a.pos[0], &l.a, &p.c)) < 0 ||
        (rc = make_strand(&p.c, &p.law)) < 0 ||
        (rc = nf_io_set_claim(&l.out, dir, "predict")) < 0)
        goto failed;
    double M = NAN;
    if ((code = number_opt("predict", "--M", M_text, &M))) goto done;
    if ((rc = nf_predict_gamma0(p.c.lattice.kind, p.c.lattice.angle, p.law, M, &p.pr)) <
        0)
        goto failed;
    nf_strand_get_info(p.law, &p.in);
    table_conditions(&p);
    memset(&p.res, 0, sizeof p.res);
    if (p.simulate) {
        rc = nf_puretest_run(&p.c, p.law, &p.res, NULL, NULL, NULL, NULL, NULL);
        if (rc < 0) goto failed;
        if (p.res.outcome < 0) {
            fprintf(stderr, "netfrac: predict --simulate: %s: %s\n",
                    nf_outcome_name(p.res.outcome), p.res.message);
            code = EXIT_NO_ANSWER;
            goto done;
        }
    }
    if (!(l.root = predict_json(&p))) {
        rc = nf_error(NF_ENOMEM, "writing predict.json: out of memory");
        goto failed;
    }
    if ((rc = out_begin(&l.o, dir, "predict")) < 0 ||
        (rc = out_json(&l.o, "predict.json", l.root)) < 0 ||
        (rc = write_case_ini(&l.o, &p.c)) < 0 ||
        (rc = out_commit(&l.o, "predict.json")) < 0)
        goto failed;
    print_predict(&p, dir);
    goto done;
failed:
    code = lab_fail(&l, rc);
done:
    code = lab_close(&l, code);
    nf_strand_destroy(&p.law);
    return code;
}

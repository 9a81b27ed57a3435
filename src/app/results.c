/* results.c - the results schema of a pure-shear run (results.h): the
 * tables of the fields of results.json's "results", of the solver counters
 * and of a sweep's columns, their writers, and their print for the docs.
 *
 * Method. A row says where its value comes from as an offset into
 * nf_puretest_result or nf_solver_stats (as config_keys.c's key table does into
 * nf_case), checked against the member's C type when the table is compiled
 * (MEMBER); the few values that are computed are named by their nf_result_from.
 * A sweep's column that is read back from a case's results.json refers to its
 * row of nf_result_fields, so the name is spelled once. */
#include "netfrac/results.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "netfrac/io.h"
#include "netfrac/lattice.h"
#include "netfrac/petsc_backend.h"

/* offsetof(S, m), a compile error unless S.m has type T */
#define MEMBER(S, T, m) _Generic(((S *)0)->m, T : offsetof(S, m))

/* a member of nf_puretest_result: a number, a count or a text */
#define R_NUM(m)                                                                         \
    NF_RESULT_NUMBER, NF_FROM_RESULT, MEMBER(nf_puretest_result, double, m),             \
        "nf_puretest_result." #m
#define R_INT(m)                                                                         \
    NF_RESULT_INTEGER, NF_FROM_RESULT, MEMBER(nf_puretest_result, int64_t, m),           \
        "nf_puretest_result." #m
#define R_TEXT(m)                                                                        \
    NF_RESULT_STRING, NF_FROM_RESULT, MEMBER(nf_puretest_result, char *, m),             \
        "nf_puretest_result." #m
/* a counter summed over both samples */
#define R_SUM(m)                                                                         \
    NF_RESULT_INTEGER, NF_FROM_STATS_SUM, MEMBER(nf_solver_stats, int64_t, m),           \
        "notched_stats." #m " + unnotched_stats." #m
/* a member of nf_solver_stats */
#define S_INT(m)                                                                         \
    NF_RESULT_INTEGER, NF_FROM_SOLVER_STATS, MEMBER(nf_solver_stats, int64_t, m),        \
        "nf_solver_stats." #m
#define S_NUM(m)                                                                         \
    NF_RESULT_NUMBER, NF_FROM_SOLVER_STATS, MEMBER(nf_solver_stats, double, m),          \
        "nf_solver_stats." #m

/* a value computed from the result or the case */
#define CALC(type, from, source) type, from, 0, source

const nf_result_field nf_result_fields[NF_RESULT_COUNT] = {
    [NF_RESULT_GAMMA0] = {"gamma0", R_NUM(gamma0), "force/length",
                          "intrinsic fracture energy: (U(h_c) - U(h0)) of the un-notched "
                          "sample per crack-plane section"},
    [NF_RESULT_M] = {"M", R_NUM(M), "1/length (3D: 1/length^2)",
                     "strands crossing the crack plane per unit section (closed form)"},
    [NF_RESULT_GAMMA0_OVER_M] = {"gamma0_over_M", R_NUM(gamma0_over_M), "force*length",
                                 "gamma0/M: energy per strand crossing the crack plane"},
    [NF_RESULT_ALPHA] = {"alpha", R_NUM(alpha), "-", "gamma0/(M f_f L_f)"},
    [NF_RESULT_H_C_OVER_H0] = {"h_c_over_h0", R_NUM(h_c_over_h0), "-",
                               "critical stretch: the notched sample's first strand "
                               "reaches L_f"},
    [NF_RESULT_U_STRAND] = {"U_strand", R_NUM(U_strand), "force*length",
                            "energy of one strand from L0 to L_f, int f dL"},
    [NF_RESULT_LAKE_THOMAS_RATIO] = {"lake_thomas_ratio", R_NUM(lake_thomas_ratio), "-",
                                     "gamma0/(M U_strand)"},
    [NF_RESULT_NODES] = {"nodes", R_INT(nodes), "-", "nodes of the notched sample"},
    [NF_RESULT_STRANDS] = {"strands", R_INT(strands), "-",
                           "strands of the notched sample"},
    [NF_RESULT_LOAD_STEPS] = {"load_steps", R_SUM(load_steps), "-",
                              "accepted load steps, both samples"},
    [NF_RESULT_NEWTON_ITERATIONS] = {"newton_iterations", R_SUM(newton_iterations), "-",
                                     "Newton iterations, both samples"},
    [NF_RESULT_FACTORIZATIONS] = {"factorizations", R_SUM(factorizations), "-",
                                  "numeric factorisations, both samples"},
    [NF_RESULT_WALL_TIME_S] = {"wall_time_s", R_NUM(wall_time_s), "s",
                               "wall time of the test", NF_RESULT_CLOCK},
    [NF_RESULT_MPI_RANKS] = {"mpi_ranks",
                             CALC(NF_RESULT_INTEGER, NF_FROM_MPI_RANKS,
                                  "solver.backend = petsc: nf_petsc_size(); else 1"),
                             "-", "MPI ranks the run was spread over"},
    [NF_RESULT_OUTCOME] = {"outcome",
                           CALC(NF_RESULT_STRING, NF_FROM_OUTCOME_NAME,
                                "nf_outcome_name(nf_puretest_result.outcome)"),
                           "-",
                           "how the test ended: rupture, broken at h0, no rupture, ..."},
    [NF_RESULT_OUTCOME_CODE] = {"outcome_code",
                                CALC(NF_RESULT_INTEGER, NF_FROM_OUTCOME_CODE,
                                     "nf_puretest_result.outcome"),
                                "-", "the same as a number: > 0 an answer, < 0 none"},
    [NF_RESULT_MESSAGE] = {"message", R_TEXT(message), "-", "the outcome in words"},
    [NF_RESULT_H_C] = {"h_c", R_NUM(h_c), "length", "critical grip height"},
    [NF_RESULT_H0] = {"h0", R_NUM(h0), "length", "sample height at rest"},
    [NF_RESULT_W0] = {"w0", R_NUM(w0), "length", "sample width at rest"},
    [NF_RESULT_T0] = {"t0", R_NUM(t0), "length", "sample thickness (3D only)",
                      NF_RESULT_3D},
    [NF_RESULT_SECTION] = {"section", R_NUM(section), "length^2",
                           "crack-plane reference section w0 t0 (3D only)", NF_RESULT_3D},
    [NF_RESULT_M_COUNTED] = {"M_counted", R_NUM(M_counted), "1/length (3D: 1/length^2)",
                             "M counted on the sample, a check of the closed form"},
    [NF_RESULT_GAMMA0_INTEGRATED] =
        {"gamma0_integrated", R_NUM(gamma0_integrated), "force/length",
         "a check: trapezoid of s dh of the un-notched curve"},
    [NF_RESULT_GAMMA0_CELL] = {"gamma0_cell", R_NUM(gamma0_cell), "force/length",
                               "a check: periodic unit cell, h0 W(h_c/h0)"},
    [NF_RESULT_DOFS] = {"dofs", R_INT(dofs), "-",
                        "free coordinates of the notched sample"},
    [NF_RESULT_NOTCHED_STRANDS] = {"notched_strands", R_INT(notched_strands), "-",
                                   "strands removed to make the notch"},
    [NF_RESULT_H_C_REL_UNCERTAINTY] = {"h_c_rel_uncertainty", R_NUM(h_c_rel_uncertainty),
                                       "-", "bracket width of h_c / h_c at the end"},
    [NF_RESULT_CRITICAL_STRAND] = {"critical_strand", R_INT(critical_strand), "-",
                                   "index of the first strand to reach L_f"},
    [NF_RESULT_CRITICAL_X] = {"critical_x", R_NUM(critical_x), "length",
                              "its midpoint at rest, x"},
    [NF_RESULT_CRITICAL_Y] = {"critical_y", R_NUM(critical_y), "length",
                              "its midpoint at rest, y"},
    [NF_RESULT_COARSE_STRETCH_MAX] = {"coarse_stretch_max", R_NUM(coarse_stretch_max),
                                      "-",
                                      "longest coarse strand (L/m)/L_f at h_c (0: none)"},
    [NF_RESULT_COARSE_FINE_RADIUS] = {"coarse_fine_radius", R_NUM(coarse_fine_radius),
                                      "L0",
                                      "network.coarse = auto: the fine region used "
                                      "(null: off)",
                                      NF_RESULT_OPTIONAL},
    [NF_RESULT_COARSE_LEVEL_WIDTH] = {"coarse_level_width", R_NUM(coarse_level_width),
                                      "-",
                                      "network.coarse = auto: cells per level used "
                                      "(null: off)",
                                      NF_RESULT_OPTIONAL},
    [NF_RESULT_COARSE_BAND_ALONG] = {"coarse_band_along", R_NUM(coarse_band_along), "-",
                                     "network.coarse = auto: reach of the bands along "
                                     "the tip's rays used [R_l] (0: none; null: off)",
                                     NF_RESULT_OPTIONAL},
    [NF_RESULT_COARSE_BAND_ACROSS] = {"coarse_band_across", R_NUM(coarse_band_across),
                                      "-",
                                      "network.coarse = auto: half-width of the bands "
                                      "used [R_l] (0: none; null: off)",
                                      NF_RESULT_OPTIONAL},
    [NF_RESULT_SOLVER] = {"solver",
                          CALC(NF_RESULT_OBJECT, NF_FROM_STATS,
                               "nf_puretest_result.notched_stats, unnotched_stats"),
                          "-",
                          "work counters and timings per sample: notched, unnotched"},
};

const nf_result_field nf_solver_fields[NF_SOLVER_FIELD_COUNT] = {
    {"load_steps", S_INT(load_steps), "-",
     "accepted load steps (h_c refinement included)", NF_RESULT_LOADING},
    {"newton_iterations", S_INT(newton_iterations), "-", "Newton iterations", 0},
    {"factorizations", S_INT(factorizations), "-", "numeric Cholesky factorisations", 0},
    {"analyses", S_INT(analyses), "-", "symbolic analyses", NF_RESULT_LOADING},
    {"shifted", S_INT(shifted), "-", "factorisations that needed a shift", 0},
    {"step_cuts", S_INT(step_cuts), "-", "load steps halved after a failure",
     NF_RESULT_LOADING},
    {"saddle_escapes", S_INT(saddle_escapes), "-",
     "converged points rejected as not minima", 0},
    {"attained", S_INT(attained), "-", "converged at Newton's attainable accuracy", 0},
    {"marginal", S_INT(marginal), "-",
     "converged where the negative curvature is below round-off", 0},
    {"t_assembly", S_NUM(t_assembly), "s", "time in assembly", NF_RESULT_CLOCK},
    {"t_factor", S_NUM(t_factor), "s", "time in factorisations", NF_RESULT_CLOCK},
    {"t_solve", S_NUM(t_solve), "s", "time in solves", NF_RESULT_CLOCK},
    {"t_linesearch", S_NUM(t_linesearch), "s", "time in line searches", NF_RESULT_CLOCK},
    {"t_total", S_NUM(t_total), "s", "time of the sample's Newton", NF_RESULT_CLOCK},
};

/* A sweep's columns: own rows, or a row of nf_result_fields (field >= 0). */
#define OWN(name, type, unit, from, source, meaning)                                     \
    { name, type, unit, meaning, source, from, -1 }
#define RUN(id, from, source)                                                            \
    { NULL, 0, NULL, NULL, source, from, id }
static const nf_sweep_column columns[NF_COLUMN_COUNT] = {
    [NF_COLUMN_ID] = OWN("id", NF_RESULT_STRING, "-", NF_COLUMN_FROM_SWEEP,
                         "a hash of every key of the case", "the case"),
    [NF_COLUMN_STATUS] = OWN("status", NF_RESULT_STRING, "-", NF_COLUMN_FROM_SWEEP,
                             "the worker's exit and its results.json",
                             "ok: the run gave a result; failed"),
    [NF_COLUMN_LATTICE] = OWN("lattice", NF_RESULT_STRING, "-", NF_COLUMN_FROM_CASE,
                              "network.lattice", "the lattice"),
    [NF_COLUMN_N_LOOP] =
        OWN("n_loop", NF_RESULT_INTEGER, "-", NF_COLUMN_FROM_CASE,
            "nf_lattice_n_loop(network.lattice)", "strands of the smallest closed loop"),
    [NF_COLUMN_LAYERS] = OWN("layers", NF_RESULT_INTEGER, "-", NF_COLUMN_FROM_CASE,
                             "network.layers", "sample height in layers"),
    [NF_COLUMN_ANGLE] = OWN("angle", NF_RESULT_NUMBER, "degree", NF_COLUMN_FROM_CASE,
                            "network.angle", "lattice rotation"),
    [NF_COLUMN_LAW] = OWN("law", NF_RESULT_STRING, "-", NF_COLUMN_FROM_CASE, "strand.law",
                          "the strand law"),
    [NF_COLUMN_REFERENCE] = OWN("reference", NF_RESULT_STRING, "-", NF_COLUMN_FROM_CASE,
                                "strand.reference", "the reference state"),
    [NF_COLUMN_K2_OVER_K1] =
        OWN("K2_over_K1", NF_RESULT_NUMBER, "-", NF_COLUMN_FROM_STRAND,
            "nf_strand_info.K2 / K1", "m-FJC strain stiffening (null: other laws)"),
    [NF_COLUMN_F_F] = OWN("f_f", NF_RESULT_NUMBER, "force", NF_COLUMN_FROM_STRAND,
                          "nf_strand_info.f_f", "strand rupture force"),
    [NF_COLUMN_L_F] = OWN("L_f", NF_RESULT_NUMBER, "length", NF_COLUMN_FROM_STRAND,
                          "nf_strand_info.L_f", "strand length at rupture"),
    [NF_COLUMN_L0] = OWN("L0", NF_RESULT_NUMBER, "length", NF_COLUMN_FROM_STRAND,
                         "nf_strand_info.L0", "strand length at rest, the spacing"),
    [NF_COLUMN_U_STRAND] =
        RUN(NF_RESULT_U_STRAND, NF_COLUMN_FROM_STRAND, "nf_strand_info.U_strand"),
    [NF_COLUMN_M] = RUN(NF_RESULT_M, NF_COLUMN_FROM_CASE,
                        "nf_lattice_M_of(the case's lattice at L0)"),
    [NF_COLUMN_GAMMA0] = RUN(NF_RESULT_GAMMA0, NF_COLUMN_FROM_RUN, NULL),
    [NF_COLUMN_GAMMA0_OVER_M] = RUN(NF_RESULT_GAMMA0_OVER_M, NF_COLUMN_FROM_RUN, NULL),
    [NF_COLUMN_ALPHA] = RUN(NF_RESULT_ALPHA, NF_COLUMN_FROM_RUN, NULL),
    [NF_COLUMN_H_C_OVER_H0] = RUN(NF_RESULT_H_C_OVER_H0, NF_COLUMN_FROM_RUN, NULL),
    [NF_COLUMN_LAKE_THOMAS_RATIO] =
        RUN(NF_RESULT_LAKE_THOMAS_RATIO, NF_COLUMN_FROM_RUN, NULL),
    [NF_COLUMN_NODES] = RUN(NF_RESULT_NODES, NF_COLUMN_FROM_RUN, NULL),
    [NF_COLUMN_STRANDS] = RUN(NF_RESULT_STRANDS, NF_COLUMN_FROM_RUN, NULL),
    [NF_COLUMN_WALL_TIME_S] =
        OWN("wall_time_s", NF_RESULT_NUMBER, "s", NF_COLUMN_FROM_SWEEP,
            "the worker's wall time, to the ms", "wall time of the case's worker"),
    [NF_COLUMN_OUTCOME] = RUN(NF_RESULT_OUTCOME, NF_COLUMN_FROM_RUN,
                              "results.outcome; failed: what ended the worker"),
    [NF_COLUMN_REASON] = OWN("reason", NF_RESULT_STRING, "-", NF_COLUMN_FROM_RUN,
                             "results.message; failed: the worker's last line",
                             "the outcome in words, or why the case failed"),
};

const char *nf_result_type_name(nf_result_type t) {
    static const char *const names[] = {"number", "integer", "text",
                                        "object", "bool",    "array"};
    return t >= 0 && t <= NF_RESULT_ARRAY ? names[t] : "?";
}

const char *nf_result_name(nf_result_id id) {
    return id >= 0 && id < NF_RESULT_COUNT ? nf_result_fields[id].name : NULL;
}

/* ---- writers ------------------------------------------------------------------ */

static const void *at(const void *base, size_t offset) {
    return (const char *)base + offset;
}

/* One field f of the block named name into o; v: the struct its offset is in. */
static void add_field(cJSON *o, const char *name, const nf_result_field *f, const void *v,
                      int *oom) {
    if (f->type == NF_RESULT_NUMBER)
        nf_io_json_num(o, name, *(const double *)at(v, f->offset), oom);
    else if (f->type == NF_RESULT_INTEGER)
        nf_io_json_int(o, name, *(const int64_t *)at(v, f->offset), oom);
    else
        nf_io_json_str(o, name, (const char *)at(v, f->offset), oom);
}

void nf_results_add_as(void *obj, const char *name, nf_result_id id, const nf_case *c,
                       const nf_puretest_result *r, int *oom) {
    const nf_result_field *f = &nf_result_fields[id];
    const nf_solver_stats *a = &r->notched_stats, *b = &r->unnotched_stats;
    switch (f->from) {
    case NF_FROM_RESULT:
        add_field(obj, name, f, r, oom);
        break;
    case NF_FROM_OUTCOME_CODE:
        nf_io_json_int(obj, name, r->outcome, oom);
        break;
    case NF_FROM_OUTCOME_NAME:
        nf_io_json_str(obj, name, nf_outcome_name(r->outcome), oom);
        break;
    case NF_FROM_STATS_SUM:
        nf_io_json_int(
            obj, name,
            *(const int64_t *)at(a, f->offset) + *(const int64_t *)at(b, f->offset), oom);
        break;
    case NF_FROM_MPI_RANKS:
        nf_io_json_int(obj, name,
                       c->solver.backend == NF_BACKEND_PETSC ? nf_petsc_size() : 1, oom);
        break;
    case NF_FROM_STATS: {
        cJSON *s = cJSON_AddObjectToObject((cJSON *)obj, name);
        if (!s) *oom = 1;
        nf_results_add_solver(s, "notched", a, 0, oom);
        nf_results_add_solver(s, "unnotched", b, 0, oom);
        break;
    }
    default: /* NF_FROM_SOLVER_STATS: a row of nf_solver_fields, not of this block */
        *oom = 1;
    }
}

void nf_results_add(void *obj, nf_result_id id, const nf_case *c,
                    const nf_puretest_result *r, int *oom) {
    nf_results_add_as(obj, nf_result_fields[id].name, id, c, r, oom);
}

void nf_results_add_all(void *obj, const nf_case *c, const nf_puretest_result *r,
                        int *oom) {
    for (int id = 0; id < NF_RESULT_COUNT; id++)
        if (!(nf_result_fields[id].flags & NF_RESULT_3D) || r->t0 > 0)
            nf_results_add(obj, (nf_result_id)id, c, r, oom);
}

void nf_results_add_solver(void *obj, const char *name, const nf_solver_stats *st,
                           int decay, int *oom) {
    cJSON *s = cJSON_AddObjectToObject((cJSON *)obj, name);
    if (!s) *oom = 1;
    for (int j = 0; j < NF_SOLVER_FIELD_COUNT; j++) {
        const nf_result_field *f = &nf_solver_fields[j];
        if (!(decay && (f->flags & NF_RESULT_LOADING))) add_field(s, f->name, f, st, oom);
    }
}

/* ---- a sweep's table ---------------------------------------------------------- */

nf_sweep_column nf_sweep_column_of(nf_column_id j) {
    nf_sweep_column col = columns[j];
    if (col.field >= 0) {
        const nf_result_field *f = &nf_result_fields[col.field];
        col.name = f->name, col.type = f->type, col.unit = f->unit;
        col.meaning = f->meaning;
    }
    return col;
}

const char *nf_sweep_column_name(nf_column_id j) {
    return columns[j].field >= 0 ? nf_result_fields[columns[j].field].name
                                 : columns[j].name;
}

void nf_sweep_record_head(void *rec, const nf_sweep_outcome *o, int *oom) {
    nf_io_json_str(rec, nf_sweep_column_name(NF_COLUMN_ID), o->id, oom);
    nf_io_json_str(rec, nf_sweep_column_name(NF_COLUMN_STATUS), o->ok ? "ok" : "failed",
                   oom);
}

/* The value of a column taken from the case or its strand. */
static void add_case_column(cJSON *rec, nf_column_id j, const nf_case *c,
                            const nf_strand_info *in, int *oom) {
    const char *name = nf_sweep_column_name(j);
    const int kind = c->lattice.kind;
    nf_lattice_params lp = c->lattice;
    lp.L0 = in->L0;
    switch (j) {
    case NF_COLUMN_LATTICE:
        nf_io_json_str(rec, name, nf_lattice_name(kind), oom);
        break;
    case NF_COLUMN_N_LOOP:
        nf_io_json_int(rec, name, nf_lattice_n_loop(kind), oom);
        break;
    case NF_COLUMN_LAYERS:
        nf_io_json_int(rec, name, c->lattice.layers, oom);
        break;
    case NF_COLUMN_ANGLE:
        nf_io_json_num(rec, name, c->lattice.angle, oom);
        break;
    case NF_COLUMN_LAW:
        nf_io_json_str(rec, name, nf_case_law_name(c->strand.law), oom);
        break;
    case NF_COLUMN_REFERENCE:
        nf_io_json_str(rec, name, nf_case_reference_name(c->strand.reference), oom);
        break;
    case NF_COLUMN_K2_OVER_K1:
        nf_io_json_num(rec, name, in->K2 / in->K1, oom);
        break;
    case NF_COLUMN_F_F:
        nf_io_json_num(rec, name, in->f_f, oom);
        break;
    case NF_COLUMN_L_F:
        nf_io_json_num(rec, name, in->L_f, oom);
        break;
    case NF_COLUMN_L0:
        nf_io_json_num(rec, name, in->L0, oom);
        break;
    case NF_COLUMN_U_STRAND:
        nf_io_json_num(rec, name, in->U_strand, oom);
        break;
    case NF_COLUMN_M:
        nf_io_json_num(rec, name, isfinite(in->L0) ? nf_lattice_M_of(&lp) : NAN, oom);
        break;
    default:
        *oom = 1; /* not a column of the case */
    }
}

void nf_sweep_record_tail(void *rec, const nf_case *c, const nf_strand_info *in,
                          const void *res, const nf_sweep_outcome *o, int *oom) {
    for (int j = NF_COLUMN_LATTICE; j < NF_COLUMN_COUNT; j++) {
        const char *name = nf_sweep_column_name((nf_column_id)j);
        if (j == NF_COLUMN_WALL_TIME_S) {
            nf_io_json_num(rec, name, round(o->wall_s * 1000.0) / 1000.0, oom); /* ms */
        } else if (j == NF_COLUMN_OUTCOME) {
            nf_io_json_str(rec, name, o->outcome, oom);
        } else if (j == NF_COLUMN_REASON) {
            nf_io_json_str(rec, name, o->reason, oom);
        } else if (columns[j].from == NF_COLUMN_FROM_RUN) { /* numbers read back */
            const cJSON *it = cJSON_GetObjectItemCaseSensitive(res, name);
            nf_io_json_num(rec, name, cJSON_IsNumber(it) ? it->valuedouble : NAN, oom);
        } else {
            add_case_column(rec, (nf_column_id)j, c, in, oom);
        }
    }
}

/* ---- the tables for the docs -------------------------------------------------- */

void nf__results_print_blocks(FILE *fp, const char *head);

static void print_row(FILE *fp, const char *name, nf_result_type type, const char *unit,
                      const char *meaning, const char *source, unsigned flags) {
    fprintf(fp, "| `%s` | %s | %s | %s%s%s | %s |\n", name, nf_result_type_name(type),
            unit, meaning, (flags & NF_RESULT_LOADING) ? " (not in `decay_solver`)" : "",
            (flags & NF_RESULT_CLOCK) ? " (differs from run to run)" : "", source);
}

void nf_results_print(FILE *fp) {
    static const char head[] = "| field | type | unit | meaning | taken from |\n"
                               "|---|---|---|---|---|\n";
    fprintf(fp, "`results` of `results.json` (`netfrac run`):\n\n%s", head);
    for (int id = 0; id < NF_RESULT_COUNT; id++) {
        const nf_result_field *f = &nf_result_fields[id];
        print_row(fp, f->name, f->type, f->unit, f->meaning, f->source, f->flags);
    }
    fprintf(fp,
            "\n`results.solver.notched`, `results.solver.unnotched` (and "
            "`netfrac decay`'s `results.decay_solver`):\n\n%s",
            head);
    for (int j = 0; j < NF_SOLVER_FIELD_COUNT; j++) {
        const nf_result_field *f = &nf_solver_fields[j];
        print_row(fp, f->name, f->type, f->unit, f->meaning, f->source, f->flags);
    }
    fprintf(fp,
            "\nA sweep's `results.jsonl` and `results.csv` (`netfrac sweep`), a "
            "record per case: `id`, `status`, the varying keys (`section.key`), "
            "then the rest; taken from the case's keys, its strand, its run "
            "(`cases/ID/results.json`) or the sweep:\n\n%s",
            head);
    static const char *const from[] = {"case", "strand", "run", "sweep"};
    for (int j = 0; j < NF_COLUMN_COUNT; j++) {
        nf_sweep_column col = nf_sweep_column_of((nf_column_id)j);
        char source[160];
        if (!col.source) /* read back from the case's results.json */
            snprintf(source, sizeof source, "%s: results.%s", from[col.from], col.name);
        else
            snprintf(source, sizeof source, "%s: %s", from[col.from], col.source);
        print_row(fp, col.name, col.type, col.unit, col.meaning, source, 0);
    }
    nf__results_print_blocks(fp, head); /* results_blocks.c */
}

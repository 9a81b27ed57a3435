/* results.h - the results schema of a pure-shear run, defined once.
 *
 * Tables, each row a field: its JSON name, type, unit (as in the docs),
 * one-line meaning, and where its value is taken from.
 *   nf_result_fields   the "results" block of results.json (netfrac run; the
 *                      pure-shear summary of netfrac decay and the simulation
 *                      of predict --simulate write some of them, same names)
 *   nf_solver_fields   the work counters of one sample under results.solver
 *                      (notched, unnotched; decay: results.decay_solver)
 *   nf_sweep_column    the columns of a sweep's table (results.jsonl and
 *                      results.csv); those read back from a case's results.json
 *                      are rows of nf_result_fields, not a second list
 *   nf_field_block     the blocks of the other results: "derived" (every
 *                      results.json), decay's "results", fit --json, identify's
 *                      and predict's blocks; a field that is a run's field or a
 *                      sweep's column refers to its row
 * doc/usage.md's tables are what `netfrac keys --results` prints
 * (nf_results_print); tests/cli/results_schema.sh holds the two together.
 * The writers add to a cJSON object passed as void * (as io.h); a NULL object
 * or a failed add sets *oom. */
#ifndef NETFRAC_RESULTS_H
#define NETFRAC_RESULTS_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "netfrac/case.h"
#include "netfrac/puretest.h"
#include "netfrac/strand.h"

typedef enum nf_result_type {
    NF_RESULT_NUMBER,  /* a double; null when not finite */
    NF_RESULT_INTEGER, /* a count or an index */
    NF_RESULT_STRING,
    NF_RESULT_OBJECT, /* a block of fields of its own (nf_solver_fields) */
    NF_RESULT_BOOL,   /* true or false */
    NF_RESULT_ARRAY   /* a list of objects (a block of its own) */
} nf_result_type;
const char *nf_result_type_name(nf_result_type t);

/* Where a value is taken from. */
typedef enum nf_result_from {
    NF_FROM_RESULT,       /* the member of nf_puretest_result at offset */
    NF_FROM_OUTCOME_NAME, /* nf_outcome_name(nf_puretest_result.outcome) */
    NF_FROM_OUTCOME_CODE, /* nf_puretest_result.outcome (an int) */
    NF_FROM_STATS_SUM,    /* the nf_solver_stats member at offset, notched +
                             unnotched */
    NF_FROM_MPI_RANKS,    /* the ranks of solver.backend = petsc, else 1 */
    NF_FROM_STATS,        /* nf_solver_fields of the notched and the
                             un-notched sample */
    NF_FROM_SOLVER_STATS  /* the member of nf_solver_stats at offset */
} nf_result_from;

/* flags; a number without NF_RESULT_OPTIONAL is finite after a rupture */
#define NF_RESULT_3D       1u /* written for a 3D sample only (t0 > 0) */
#define NF_RESULT_CLOCK    2u /* a wall time: differs from run to run */
#define NF_RESULT_LOADING  4u /* counts a sample's loading: not in decay_solver */
#define NF_RESULT_OPTIONAL 8u /* null where it does not apply (coarse = off) */

typedef struct nf_result_field {
    const char *name; /* the JSON key */
    nf_result_type type;
    nf_result_from from;
    size_t offset;       /* NF_FROM_RESULT, _STATS_SUM, _SOLVER_STATS */
    const char *source;  /* where from, in words, for the docs */
    const char *unit;    /* "-": a pure number, a count or a text */
    const char *meaning; /* one line */
    unsigned flags;      /* NF_RESULT_* */
} nf_result_field;

/* ---- results.json "results": the fields in the order written -------------- */
#define NF_RESULTS_BLOCK "results" /* the block's key in results.json */
typedef enum nf_result_id {
    NF_RESULT_GAMMA0,
    NF_RESULT_M,
    NF_RESULT_GAMMA0_OVER_M,
    NF_RESULT_ALPHA,
    NF_RESULT_H_C_OVER_H0,
    NF_RESULT_U_STRAND,
    NF_RESULT_LAKE_THOMAS_RATIO,
    NF_RESULT_NODES,
    NF_RESULT_STRANDS,
    NF_RESULT_LOAD_STEPS,
    NF_RESULT_NEWTON_ITERATIONS,
    NF_RESULT_FACTORIZATIONS,
    NF_RESULT_WALL_TIME_S,
    NF_RESULT_MPI_RANKS,
    NF_RESULT_OUTCOME,
    NF_RESULT_OUTCOME_CODE,
    NF_RESULT_MESSAGE,
    NF_RESULT_H_C,
    NF_RESULT_H0,
    NF_RESULT_W0,
    NF_RESULT_T0,
    NF_RESULT_SECTION,
    NF_RESULT_M_COUNTED,
    NF_RESULT_GAMMA0_INTEGRATED,
    NF_RESULT_GAMMA0_CELL,
    NF_RESULT_DOFS,
    NF_RESULT_NOTCHED_STRANDS,
    NF_RESULT_H_C_REL_UNCERTAINTY,
    NF_RESULT_CRITICAL_STRAND,
    NF_RESULT_CRITICAL_X,
    NF_RESULT_CRITICAL_Y,
    NF_RESULT_COARSE_STRETCH_MAX,
    NF_RESULT_COARSE_FINE_RADIUS,
    NF_RESULT_COARSE_LEVEL_WIDTH,
    NF_RESULT_COARSE_BAND_ALONG,
    NF_RESULT_COARSE_BAND_ACROSS,
    NF_RESULT_SOLVER,
    NF_RESULT_COUNT
} nf_result_id;
extern const nf_result_field nf_result_fields[NF_RESULT_COUNT];

/* The JSON name of field id. */
const char *nf_result_name(nf_result_id id);

/* Add field id of the run (case c, its result r) to obj under its own name,
 * or under name (nf_results_add_as). */
void nf_results_add(void *obj, nf_result_id id, const nf_case *c,
                    const nf_puretest_result *r, int *oom);
void nf_results_add_as(void *obj, const char *name, nf_result_id id, const nf_case *c,
                       const nf_puretest_result *r, int *oom);
/* Every field in table order (those flagged NF_RESULT_3D when r->t0 > 0):
 * the "results" block of results.json. */
void nf_results_add_all(void *obj, const nf_case *c, const nf_puretest_result *r,
                        int *oom);

/* ---- results.solver.notched / .unnotched ---------------------------------- */
#define NF_SOLVER_FIELD_COUNT 14
extern const nf_result_field nf_solver_fields[NF_SOLVER_FIELD_COUNT];

/* The counters st as the object obj.name; decay = 1: without the fields
 * flagged NF_RESULT_LOADING (results.decay_solver). */
void nf_results_add_solver(void *obj, const char *name, const nf_solver_stats *st,
                           int decay, int *oom);

/* ---- a sweep's table ----------------------------------------------------------
 * A record (a line of results.jsonl, a row of results.csv) holds id and
 * status, then the sweep's varying keys (section.key), then the columns from
 * NF_COLUMN_LATTICE on. */
typedef enum nf_column_id {
    NF_COLUMN_ID,
    NF_COLUMN_STATUS,
    NF_COLUMN_LATTICE, /* the first after the varying keys */
    NF_COLUMN_N_LOOP,
    NF_COLUMN_LAYERS,
    NF_COLUMN_ANGLE,
    NF_COLUMN_LAW,
    NF_COLUMN_REFERENCE,
    NF_COLUMN_K2_OVER_K1,
    NF_COLUMN_F_F,
    NF_COLUMN_L_F,
    NF_COLUMN_L0,
    NF_COLUMN_U_STRAND,
    NF_COLUMN_M,
    NF_COLUMN_GAMMA0,
    NF_COLUMN_GAMMA0_OVER_M,
    NF_COLUMN_ALPHA,
    NF_COLUMN_H_C_OVER_H0,
    NF_COLUMN_LAKE_THOMAS_RATIO,
    NF_COLUMN_NODES,
    NF_COLUMN_STRANDS,
    NF_COLUMN_WALL_TIME_S,
    NF_COLUMN_OUTCOME,
    NF_COLUMN_REASON,
    NF_COLUMN_COUNT
} nf_column_id;

/* Where a column's value is taken from. */
typedef enum nf_column_from {
    NF_COLUMN_FROM_CASE,   /* the case's keys */
    NF_COLUMN_FROM_STRAND, /* nf_strand_info of the case's strand */
    NF_COLUMN_FROM_RUN,    /* results.NAME of the case's results.json */
    NF_COLUMN_FROM_SWEEP   /* the sweep's own: id, status, the worker's wall
                              time, the outcome or why it failed */
} nf_column_from;

/* A column as written: a column that is a run's field has that field's name,
 * type, unit and meaning (field >= 0). */
typedef struct nf_sweep_column {
    const char *name;
    nf_result_type type;
    const char *unit, *meaning, *source;
    nf_column_from from;
    int field; /* nf_result_id, or -1 */
} nf_sweep_column;
nf_sweep_column nf_sweep_column_of(nf_column_id j);
const char *nf_sweep_column_name(nf_column_id j);

/* A finished case as the sweep saw it. */
typedef struct nf_sweep_outcome {
    const char *id;      /* the case's id */
    int ok;              /* 1: the run gave a results.json with an outcome */
    double wall_s;       /* the worker's wall time [s] (recorded to the ms) */
    const char *outcome; /* results.outcome, or what ended the worker */
    const char *reason;  /* results.message, or why it failed */
} nf_sweep_outcome;

/* The record's id and status (NF_COLUMN_ID, NF_COLUMN_STATUS) into rec. */
void nf_sweep_record_head(void *rec, const nf_sweep_outcome *o, int *oom);
/* The columns from NF_COLUMN_LATTICE on into rec: of case c, its strand in
 * (NAN where the strand could not be made), the "results" object res of the
 * case's results.json (a cJSON object; NULL: null values) and o. */
void nf_sweep_record_tail(void *rec, const nf_case *c, const nf_strand_info *in,
                          const void *res, const nf_sweep_outcome *o, int *oom);

/* ---- the blocks of the other results -----------------------------------------
 * A block's field: its own name, type, unit, meaning and source, or (run >= 0,
 * column >= 0) a run's field or a sweep's column whose name, unit and meaning
 * it takes where its own are NULL. */
typedef struct nf_block_field {
    const char *name; /* NULL: the referred row's */
    nf_result_type type;
    const char *unit, *meaning; /* NULL: the referred row's */
    const char *source;         /* where from, in words */
    int run;                    /* nf_result_id, or -1 */
    int column;                 /* nf_column_id, or -1 */
    unsigned flags;             /* NF_RESULT_CLOCK */
} nf_block_field;

/* A block: its JSON key (NULL: keyed by the writer, e.g. by lattice), its
 * heading in the docs, its n fields in the order written. */
typedef struct nf_field_block {
    const char *key;
    const char *doc;
    const nf_block_field *fields;
    int n;
} nf_field_block;

/* Row j of block b with its references resolved. */
nf_block_field nf_block_field_of(const nf_field_block *b, int j);
/* The JSON name of row j of block b. */
const char *nf_block_field_name(const nf_field_block *b, int j);

/* A writer of one block's object: rows are written in table order (a row may
 * be left out, never written before one above it) with the row's type; a
 * row out of order or of another type sets *oom (a writer's bug, caught by
 * the tests). */
typedef struct nf_field_writer {
    void *obj; /* the block's cJSON object (NULL: *oom set) */
    const nf_field_block *b;
    int next;
    int *oom;
} nf_field_writer;
/* Write into obj (an object the caller made), or into a new object under
 * b->key in parent (nf_fields_open). */
nf_field_writer nf_fields_begin(void *obj, const nf_field_block *b, int *oom);
nf_field_writer nf_fields_open(void *parent, const nf_field_block *b, int *oom);
void nf_fields_num(nf_field_writer *w, int j, double v);
void nf_fields_int(nf_field_writer *w, int j, int64_t v);
void nf_fields_str(nf_field_writer *w, int j, const char *v);
void nf_fields_bool(nf_field_writer *w, int j, int v);
/* A row that is a run's field (run >= 0), from the run r of case c. */
void nf_fields_run(nf_field_writer *w, int j, const nf_case *c,
                   const nf_puretest_result *r);
/* The name of row j of type t, checked as the writers above: for an object or
 * an array the caller adds itself (NULL with *oom set if out of order). */
const char *nf_fields_take(nf_field_writer *w, int j, nf_result_type t);

typedef enum nf_derived_id {
    NF_DERIVED_LAW,
    NF_DERIVED_REFERENCE,
    NF_DERIVED_F_F,
    NF_DERIVED_L_F,
    NF_DERIVED_L0,
    NF_DERIVED_K1,
    NF_DERIVED_K2,
    NF_DERIVED_LX,
    NF_DERIVED_K_LIN,
    NF_DERIVED_K0,
    NF_DERIVED_F_L0,
    NF_DERIVED_U_STRAND,
    NF_DERIVED_TABLE_POINTS,
    NF_DERIVED_COUNT
} nf_derived_id;
extern const nf_field_block nf_derived_block;

typedef enum nf_decay_result_id {
    NF_DECAY_RESULT_U_STRAND,
    NF_DECAY_RESULT_U_NONLOCAL,
    NF_DECAY_RESULT_U_TOTAL,
    NF_DECAY_RESULT_N_SPRINGS,
    NF_DECAY_RESULT_EQUIVALENT_TOL_OVER_LF,
    NF_DECAY_RESULT_DISTANCE_SPREAD_OVER_LF,
    NF_DECAY_RESULT_GAMMA0_OVER_M,
    NF_DECAY_RESULT_RELATIVE_DIFFERENCE,
    NF_DECAY_RESULT_U_STRAND_OVER_FL,
    NF_DECAY_RESULT_U_NONLOCAL_OVER_FL,
    NF_DECAY_RESULT_U_TOTAL_OVER_FL,
    NF_DECAY_RESULT_ALPHA,
    NF_DECAY_RESULT_END_DISTANCE_OVER_LF,
    NF_DECAY_RESULT_RELAXATION_LENGTH_OVER_LF,
    NF_DECAY_RESULT_N_LOOP,
    NF_DECAY_RESULT_N_LOOP_MINUS_2,
    NF_DECAY_RESULT_END,
    NF_DECAY_RESULT_END_CODE,
    NF_DECAY_RESULT_MESSAGE,
    NF_DECAY_RESULT_SPRING_STIFFNESS,
    NF_DECAY_RESULT_SPRING_STIFFNESS_OVER_STRAND,
    NF_DECAY_RESULT_STRAND_STIFFNESS,
    NF_DECAY_RESULT_ENERGY_BALANCE_ERROR,
    NF_DECAY_RESULT_ENERGY_BALANCE_TOL,
    NF_DECAY_RESULT_ENERGY_BALANCE_OK,
    NF_DECAY_RESULT_NETWORK_ENERGY_DROP,
    NF_DECAY_RESULT_U_INTACT,
    NF_DECAY_RESULT_U_CUT,
    NF_DECAY_RESULT_U_RELEASE_DIRECT,
    NF_DECAY_RESULT_U_STRAND_AT_H_C,
    NF_DECAY_RESULT_L_START_OVER_LF,
    NF_DECAY_RESULT_F_START_OVER_FF,
    NF_DECAY_RESULT_DISTANCE_LAST_OVER_LF,
    NF_DECAY_RESULT_FORCE_LAST_OVER_FF,
    NF_DECAY_RESULT_STRETCH_MAX_OTHER,
    NF_DECAY_RESULT_STEPS,
    NF_DECAY_RESULT_REJECTED_STEPS,
    NF_DECAY_RESULT_NEWTON_ITERATIONS,
    NF_DECAY_RESULT_FACTORIZATIONS,
    NF_DECAY_RESULT_DECAY_WALL_TIME_S,
    NF_DECAY_RESULT_DECAY_SOLVER,
    NF_DECAY_RESULT_CRITICAL_STRAND,
    NF_DECAY_RESULT_GAMMA0,
    NF_DECAY_RESULT_M,
    NF_DECAY_RESULT_H_C_OVER_H0,
    NF_DECAY_RESULT_LAKE_THOMAS_RATIO,
    NF_DECAY_RESULT_NODES,
    NF_DECAY_RESULT_STRANDS,
    NF_DECAY_RESULT_PURETEST_WALL_TIME_S,
    NF_DECAY_RESULT_COUNT
} nf_decay_result_id;
extern const nf_field_block nf_decay_block;

typedef enum nf_fit_id {
    NF_FIT_ALPHA,
    NF_FIT_R2,
    NF_FIT_N,
    NF_FIT_MAX_REL_DEV,
    NF_FIT_ALPHA_LS,
    NF_FIT_R2_LS,
    NF_FIT_SLOPE_LOG,
    NF_FIT_R2_SLOPE,
    NF_FIT_RATIO_MEAN,
    NF_FIT_RATIO_SD,
    NF_FIT_N_LOOP,
    NF_FIT_ALPHA_OVER_N_LOOP_MINUS_2,
    NF_FIT_LOOP_FIT_C,
    NF_FIT_LOOP_FIT_R2,
    NF_FIT_LAKE_THOMAS_RATIO_MIN,
    NF_FIT_LAKE_THOMAS_RATIO_MEAN,
    NF_FIT_LAKE_THOMAS_RATIO_MAX,
    NF_FIT_K2_OVER_K1_MIN,
    NF_FIT_K2_OVER_K1_MAX,
    NF_FIT_CASES,
    NF_FIT_COUNT
} nf_fit_id;
extern const nf_field_block nf_fit_block;

typedef enum nf_fit_case_id {
    NF_FIT_CASE_ID,
    NF_FIT_CASE_F_F,
    NF_FIT_CASE_L_F,
    NF_FIT_CASE_K2_OVER_K1,
    NF_FIT_CASE_GAMMA0_OVER_M,
    NF_FIT_CASE_ALPHA,
    NF_FIT_CASE_LAKE_THOMAS_RATIO,
    NF_FIT_CASE_COUNT
} nf_fit_case_id;
extern const nf_field_block nf_fit_case_block;

typedef enum nf_identify_input_id {
    NF_IDENTIFY_INPUT_CURVE,
    NF_IDENTIFY_INPUT_ROWS,
    NF_IDENTIFY_INPUT_H0,
    NF_IDENTIFY_INPUT_W0,
    NF_IDENTIFY_INPUT_LENGTH_UNIT,
    NF_IDENTIFY_INPUT_FORCE_UNIT,
    NF_IDENTIFY_INPUT_LAMBDA_MAX,
    NF_IDENTIFY_INPUT_MODEL,
    NF_IDENTIFY_INPUT_COUNT
} nf_identify_input_id;
extern const nf_field_block nf_identify_input_block;

typedef enum nf_identify_id {
    NF_IDENTIFY_LAW,
    NF_IDENTIFY_RESIDUAL,
    NF_IDENTIFY_K1,
    NF_IDENTIFY_K1_SD,
    NF_IDENTIFY_K2,
    NF_IDENTIFY_K2_SD,
    NF_IDENTIFY_LX,
    NF_IDENTIFY_LX_SD,
    NF_IDENTIFY_K2_OVER_K1,
    NF_IDENTIFY_RMS_REL,
    NF_IDENTIFY_MAX_REL,
    NF_IDENTIFY_R2,
    NF_IDENTIFY_ITERATIONS,
    NF_IDENTIFY_STARTS,
    NF_IDENTIFY_COUNT
} nf_identify_id;
extern const nf_field_block nf_identify_block;

typedef enum nf_identify_cell_id {
    NF_IDENTIFY_CELL_K1,
    NF_IDENTIFY_CELL_K2,
    NF_IDENTIFY_CELL_LX,
    NF_IDENTIFY_CELL_RMS_REL,
    NF_IDENTIFY_CELL_COUNT
} nf_identify_cell_id;
extern const nf_field_block nf_identify_cell_block;

typedef enum nf_identify_check_id {
    NF_IDENTIFY_CHECK_LAYERS,
    NF_IDENTIFY_CHECK_OUTCOME,
    NF_IDENTIFY_CHECK_MESSAGE,
    NF_IDENTIFY_CHECK_RMS_REL_VS_MEASURED,
    NF_IDENTIFY_CHECK_MAX_REL_VS_MEASURED,
    NF_IDENTIFY_CHECK_RMS_REL_VS_CELL,
    NF_IDENTIFY_CHECK_COUNT
} nf_identify_check_id;
extern const nf_field_block nf_identify_check_block;

typedef enum nf_prediction_id {
    NF_PREDICTION_LATTICE,
    NF_PREDICTION_M,
    NF_PREDICTION_M_SOURCE,
    NF_PREDICTION_K2_OVER_K1,
    NF_PREDICTION_ALPHA,
    NF_PREDICTION_ALPHA_SPREAD,
    NF_PREDICTION_ALPHA_BASIS,
    NF_PREDICTION_ALPHA_SOURCE,
    NF_PREDICTION_TABLE_STRETCH_F,
    NF_PREDICTION_TABLE_LX_OVER_LF,
    NF_PREDICTION_STRAND_STRETCH_F,
    NF_PREDICTION_STRAND_LX_OVER_LF,
    NF_PREDICTION_OUTSIDE_TABLE_CONDITIONS,
    NF_PREDICTION_GAMMA0,
    NF_PREDICTION_GAMMA0_LO,
    NF_PREDICTION_GAMMA0_HI,
    NF_PREDICTION_GAMMA0_LAKE_THOMAS,
    NF_PREDICTION_RATIO_TO_LAKE_THOMAS,
    NF_PREDICTION_COUNT
} nf_prediction_id;
extern const nf_field_block nf_prediction_block;

typedef enum nf_simulation_id {
    NF_SIMULATION_GAMMA0,
    NF_SIMULATION_ALPHA,
    NF_SIMULATION_H_C_OVER_H0,
    NF_SIMULATION_LAKE_THOMAS_RATIO,
    NF_SIMULATION_LAYERS,
    NF_SIMULATION_NODES,
    NF_SIMULATION_WALL_TIME_S,
    NF_SIMULATION_OUTCOME,
    NF_SIMULATION_GAMMA0_OVER_PREDICTED,
    NF_SIMULATION_COUNT
} nf_simulation_id;
extern const nf_field_block nf_simulation_block;

/* Every table in Markdown (the tables of doc/usage.md). */
void nf_results_print(FILE *fp);

#endif

/* results.h - the results schema of a pure-shear run, defined once.
 *
 * Three tables, each row a field: its JSON name, type, unit (as in the docs),
 * one-line meaning, and where its value is taken from.
 *   nf_result_fields   the "results" block of results.json (netfrac run; the
 *                      pure-shear summary of netfrac decay and the simulation
 *                      of predict --simulate write some of them, same names)
 *   nf_solver_fields   the work counters of one sample under results.solver
 *                      (notched, unnotched; decay: results.decay_solver)
 *   nf_sweep_column    the columns of a sweep's table (results.jsonl and
 *                      results.csv); those read back from a case's results.json
 *                      are rows of nf_result_fields, not a second list
 * doc/usage.md's tables are what `netfrac keys --results` prints
 * (nf_results_print); tests/cli/results_schema.sh holds the two together.
 * The writers add to a cJSON object passed as void * (as io.h); a NULL object
 * or a failed add sets *oom. */
#ifndef NETFRAC_RESULTS_H
#define NETFRAC_RESULTS_H

#include <stddef.h>
#include <stdio.h>

#include "netfrac/case.h"
#include "netfrac/puretest.h"
#include "netfrac/strand.h"

typedef enum nf_result_type {
    NF_RESULT_NUMBER,  /* a double; null when not finite */
    NF_RESULT_INTEGER, /* a count or an index */
    NF_RESULT_STRING,
    NF_RESULT_OBJECT /* a block of fields of its own (nf_solver_fields) */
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

/* The three tables in Markdown (the tables of doc/usage.md). */
void nf_results_print(FILE *fp);

#endif

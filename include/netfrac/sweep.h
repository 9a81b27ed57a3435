/* sweep.h - many cases from one file: a base case plus axes to vary, run in
 * parallel worker processes, recorded line by line, resumable.
 *
 * A sweep file is a case file (the usual sections and keys) with one more
 * section, [sweep], whose keys are case keys written section.key and whose
 * values are comma-separated items; an item is a value, lin(a, b, n) (n
 * evenly spaced values from a to b) or log(a, b, n) (n values evenly spaced
 * in log10 from a to b, a, b > 0):
 *
 *   [network]
 *   layers = 16
 *   [sweep]
 *   network.lattice = triangular, square, hexagonal
 *   strand.f_f = log(1e-9, 1, 4)
 *
 * The cases are the cartesian product of the axes (the first axis varies
 * slowest). Each case has a stable id: 16 hex digits of the FNV-1a hash of
 * its full key set as nf_case_write_ini_stored() writes it (paths as
 * stored, not canonicalised as in the echo), without the keys that
 * cannot change a result (case.name, solver.threads, output.*), so an id
 * names the physics, not how the file spelled it.
 *
 * Results (in the output directory DIR):
 *   DIR/results.jsonl  one JSON object per finished case, appended with one
 *                      write() when the case ends (the record of the sweep);
 *   DIR/results.csv    the same records as a table (rebuilt from the JSON
 *                      lines when a sweep starts, then appended the same way);
 *   DIR/cases/ID/      input.ini (the case), the run's own outputs, log.txt.
 * A rerun of the same (or an extended) sweep into DIR skips every case whose
 * id is already in results.jsonl: a killed sweep loses at most the cases
 * that were running. A case that fails is recorded (status "failed", its
 * outcome and reason) and the sweep goes on.
 */
#ifndef NETFRAC_SWEEP_H
#define NETFRAC_SWEEP_H

#include <stdint.h>
#include <stdio.h>

#include "netfrac/config.h"

#define NF_SWEEP_MAX_AXES   16
#define NF_SWEEP_MAX_VALUES 10000   /* values of one axis */
#define NF_SWEEP_MAX_CASES  1000000 /* cases of one sweep */
#define NF_SWEEP_ID_LEN     16      /* hex digits of a case id */

/* Expand the value text of sweep key `key` (used in messages) into values:
 * *values (size *n, each a NUL-terminated string to pass to nf_case_set)
 * owned by the caller, freed with nf_sweep_values_free(). Generated numbers
 * are printed with 15 significant digits (so log(1e-9, 1, 10) gives 1e-09,
 * 1e-08, ...). NF_EINVAL with a message naming the key and the bad item:
 * empty items, malformed or non-finite numbers, n not an integer in
 * [2, NF_SWEEP_MAX_VALUES], lin with a = b, log with a or b <= 0 or a = b,
 * unbalanced parentheses, more than NF_SWEEP_MAX_VALUES values. */
int nf_sweep_parse_values(const char *key, const char *text, char ***values, int64_t *n);
void nf_sweep_values_free(char ***values, int64_t n);

typedef struct nf_sweep_axis {
    char key[128]; /* section.key */
    char **values; /* size n */
    int64_t n;
} nf_sweep_axis;

typedef struct nf_sweep {
    char path[NF_PATH_MAX]; /* the sweep file */
    nf_case base;           /* defaults + the file's case keys */
    char **base_sets;       /* "section.key=value" of the base, size n_base */
    int n_base;
    nf_sweep_axis axes[NF_SWEEP_MAX_AXES]; /* size n_axes */
    int n_axes;
    int64_t n_cases;                  /* product of the axis sizes (>= 1) */
    int64_t n_unique;                 /* distinct ids among them */
    int sets_threads;                 /* solver.threads given by the file */
    char (*ids)[NF_SWEEP_ID_LEN + 1]; /* id of each case, size n_cases */
} nf_sweep;

/* Read and check a sweep file: parse the base and the axes, then build and
 * validate every case (nf_case_set on a copy of the base, nf_case_validate,
 * and the strand law), so a bad value is reported before anything runs.
 * Relative strand.table paths are resolved against the file's directory.
 * NF_EINVAL naming the file, the key and the value; NF_EIO; NF_ENOMEM. */
int nf_sweep_read(const char *path, nf_sweep **out);
void nf_sweep_destroy(nf_sweep **sw);

/* Case `index` (0 <= index < n_cases): the base with the axis values set.
 * The value of each axis goes to values[a] when values is not NULL. */
int nf_sweep_case(const nf_sweep *sw, int64_t index, nf_case *c, const char **values);

/* The stable id of a case (see above): NF_SWEEP_ID_LEN hex digits + NUL. */
int nf_sweep_case_id(const nf_case *c, char id[NF_SWEEP_ID_LEN + 1]);

/* The case file of case `index`: the base's keys and the axis values, as
 * INI text (what a worker runs). */
int nf_sweep_case_ini(const nf_sweep *sw, int64_t index, FILE *fp);

/* Progress of a running sweep, reported after each finished case. */
typedef struct nf_sweep_progress {
    int64_t total;       /* distinct cases of the sweep */
    int64_t recorded;    /* in the results, this run or earlier */
    int64_t failed;      /* ... of which failed (this run) */
    int64_t running;     /* worker processes running */
    double elapsed_s;    /* since this run started */
    double eta_s;        /* estimated time to the end; < 0: not known yet */
    const char *id;      /* the case that just finished (NULL at the start) */
    const char *outcome; /* its outcome */
} nf_sweep_progress;
typedef void (*nf_sweep_progress_fn)(void *ctx, const nf_sweep_progress *p);

typedef struct nf_sweep_options {
    const char *out_dir;           /* DIR (created) */
    const char *program;           /* the netfrac executable the workers run */
    int jobs;                      /* worker processes, >= 1 */
    int threads_per_case;          /* solver.threads passed to each worker unless the
                                      sweep file sets it; 0 = leave the case's value */
    nf_sweep_progress_fn progress; /* may be NULL */
    void *ctx;
} nf_sweep_options;

typedef struct nf_sweep_summary {
    int64_t total;         /* distinct cases */
    int64_t duplicates;    /* cases of the product with an id seen before */
    int64_t skipped;       /* already recorded ok before this run */
    int64_t retried;       /* recorded as failed before this run: run again */
    int64_t run;           /* finished in this run */
    int64_t ok, failed;    /* ... by status */
    int64_t ignored_lines; /* unreadable lines in results.jsonl (left, not used) */
    double wall_time_s;
    int interrupted; /* 1: stopped by SIGINT/SIGTERM (rerun to resume) */
} nf_sweep_summary;

/* Run every case not yet recorded ok in opt->out_dir (a case recorded as
 * failed is run again and its old line removed), opt->jobs at a time, each
 * as `program run DIR/cases/ID/input.ini --out DIR/cases/ID` with its output
 * in DIR/cases/ID/log.txt (a relative DIR beginning with '-' is passed as
 * "./DIR", never as an option), and record each as it ends. SIGINT and SIGTERM
 * stop the sweep: the workers are terminated, nothing half-done is recorded,
 * sum->interrupted = 1, NF_OK. Only one sweep at a time may use DIR (a lock
 * file; NF_EIO if held). NF_EIO when DIR or the results cannot be written.
 * results.csv is rebuilt from results.jsonl with this sweep's columns (records
 * of other sweeps in DIR keep their lines, with empty cells for keys they did
 * not vary). */
int nf_sweep_run(const nf_sweep *sw, const nf_sweep_options *opt, nf_sweep_summary *sum);

/* The columns of results.csv and results.jsonl: results.h (nf_column_id). */

#endif

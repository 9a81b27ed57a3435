/* sweep_store.h - private to study/: what the three files of a sweep share.
 * sweep_spec.c reads the cases, sweep_store.c formats, appends and reloads
 * their records, sweep_pool.c runs them and hands each finished one to the
 * store. Errors follow status.h.
 */
#ifndef NF_STUDY_SWEEP_STORE_H
#define NF_STUDY_SWEEP_STORE_H

#include <cjson/cJSON.h>
#include <stddef.h>
#include <stdint.h>

#include "netfrac/sweep.h"

/* sweep_spec.c */
/* 1 if text (trimmed) is a finite number, stored in *out. */
int nf__sweep_number(const char *text, double *out);
/* qsort / bsearch order of case ids (strcmp). */
int nf__sweep_cmp_id(const void *a, const void *b);

/* sweep_store.c */
/* out = a b; 0 if it does not fit. */
int nf__sweep_join(char *out, size_t size, const char *a, const char *b);

/* A growing text buffer (CSV rows, kept lines); oom once a growth failed. */
typedef struct nf__sweep_buf {
    char *s;
    size_t n, cap;
    int oom;
} nf__sweep_buf;

/* The ids recorded ok: sorted, searched with nf__sweep_is_recorded. */
typedef struct nf__sweep_recorded {
    char (*ids)[NF_SWEEP_ID_LEN + 1]; /* sorted, size n */
    int64_t n, cap;
} nf__sweep_recorded;
int nf__sweep_is_recorded(const nf__sweep_recorded *r, const char *id);

/* The record of a finished case (its worker in case_dir; exit_status as from
 * waitpid; wall in s): NULL on out of memory. */
cJSON *nf__sweep_record(const nf_sweep *sw, int64_t index, const char *case_dir,
                        int exit_status, double wall);
/* Record r as one CSV row appended to b (b->oom on out of memory). */
void nf__sweep_csv_row(const nf_sweep *sw, const cJSON *r, nf__sweep_buf *b);
/* One write() of a whole line (O_APPEND: lines never interleave or tear). */
int nf__sweep_append(int fd, const char *path, const char *line, size_t len);
/* Reload DIR/results.jsonl into rec and rebuild DIR/results.csv (sweep_store.c
 * says how failed and superseded lines are kept). */
int nf__sweep_load_records(const nf_sweep *sw, const char *jsonl, const char *csv,
                           nf__sweep_recorded *rec, int64_t *ignored, int64_t *retried);

#endif

/* checkpoint.h - the pure-shear test's checkpoints (private to protocol/,
 * puretest.c): the file's format, writing it from the state of a run and
 * reading it back (puretest.h; methods.md §3). */
#ifndef NETFRAC_PROTOCOL_CHECKPOINT_H
#define NETFRAC_PROTOCOL_CHECKPOINT_H

#include <stddef.h>
#include <stdint.h>

#include "netfrac/path.h"
#include "netfrac/puretest.h"
#include "protocol/loading.h"

/*
 * DIR/checkpoint.bin, native byte order, every field 8 bytes:
 *   header: magic "NFCHKPT\0", format version, the case hash (case_hash:
 *     the caller's nf_case_hash, the version, the strand table's size and time), coarse
 * attempt, phase (1 notched loading, 2 locating h_c, 3 un-notched loading), n_full of the
 * notched sample, n_full of the un-notched sample (phase 3, else 0), threads, body bytes,
 * wall time so far [s]; body: phase 3: U(h0), s(h0), h_c, h_c/h0, its uncertainty, the
 * critical strand, its midpoint x, y, the coarse stretch, the notched counters, the
 *     notched state at h_c (h, x); phase 2: the regula falsi state (iteration,
 *     side, a, r(a), b, r(b), the two weights, the bracket states x_a, x_b);
 *     then the load step dh, the notched and the un-notched curves (n, then
 *     n values of h, force, s, stretch_max each), and the loading sample (h,
 *     h_prev, h_prev2, have_prev, have_prev2, easy, easy_prev, U, force,
 *     stretch, stretch_prev, which, coarse, the counters, Newton's memory, x,
 *     x_prev, x_prev2, have_tangent, the tangent over the free coordinates);
 *   trailer: FNV-1a 64 of header and body.
 * Checkpoints are polled between load steps and between the iterations that
 * locate h_c, where these are the whole state of the protocol. */

enum { PHASE_NONE = 0, PHASE_NOTCHED = 1, PHASE_REFINE = 2, PHASE_UNNOTCHED = 3 };
#define CKPT_MAGIC   "NFCHKPT" /* and its terminating NUL: 8 bytes */
#define CKPT_VERSION 3
#define CKPT_HEADER  (10 * 8) /* bytes */
#define CKPT_BODY_AT (8 * 8)  /* offset of the body size in the header */
#define FNV_BASIS    14695981039346656037ULL
#define FNV_PRIME    1099511628211ULL

/* What a run knows of its checkpoints besides the loading sample. */
typedef struct ckpt {
    nf_checkpoint *opt;
    uint64_t hash;
    int64_t attempt, threads, phase;
    double t_start, wall_before, t_last; /* [s] */
    int64_t steps_start;                 /* load steps of both samples at the start */
    const nf_curve *notched;             /* NULL: not kept (output.curves = false) */
    const nf_puretest_result *r;         /* the notched results (phase 3) */
    int64_t n_notched;                   /* n_full of the notched sample */
    const double *x_crit;                /* phase 3: the notched state at h_c */
    double h_crit, U0, s0;
} ckpt;

/* The checkpoint file, read whole and checked (ckpt_read). */
typedef struct ckpt_file {
    unsigned char *data;
    size_t size;
    char path[NF_PATH_MAX];
    int64_t attempt, phase, n_notched, n_unnotched, threads, body;
    double wall;
} ckpt_file;

/* A bounded reader of a checkpoint's bytes. */
typedef struct rbuf {
    const unsigned char *p;
    size_t n, at; /* size, position */
    int bad;      /* a read past the end was refused */
} rbuf;

const char *nf__ckpt_phase_name(int64_t phase);
/* The case a checkpoint belongs to: the caller's hash of every key that can
 * change the path (ck->case_hash; solver.threads: see puretest.h), the
 * netfrac version, and the strand table's size and modification time. */
int nf__ckpt_case_hash(const nf_case *c, uint64_t keys, uint64_t *out);
/* Write DIR/checkpoint.bin from the state of the run: the loading sample s,
 * the driver's step dh, and rs in phase 2. */
int nf__ckpt_write(ckpt *k, const nf_curve *unnotched_curve, double dh, const sample *s,
                   const refine_state *rs);
/* Read DIR/checkpoint.bin whole and check it: magic, version, size, checksum,
 * the case, an attempt of at most max_attempt. *found = 0 when there is none. */
int nf__ckpt_read(const char *dir, uint64_t hash, int64_t max_attempt, ckpt_file *f,
                  int *found);
/* The sample just built must be the one the checkpoint was written for. */
int nf__ckpt_same_size(const ckpt_file *f, const char *phase, int64_t want, int64_t have);
/* The body was read to its end and no further. */
int nf__ckpt_body_end(const ckpt_file *f, const rbuf *r);

/* Readers of the body, in the order written: a reader at its start (f NULL:
 * an empty one); phase 3's notched results into r, k (U0, s0) and the
 * notched state at h_c into x (k->n_notched), *h; phase 2's regula falsi
 * state (its bracket states allocated); then the load step, the notched and
 * the un-notched curves (each may be NULL: skipped) and the loading sample. */
rbuf nf__ckpt_body(const ckpt_file *f);
void nf__ckpt_read_notched(rbuf *rb, nf_puretest_result *r, ckpt *k, double *x,
                           double *h);
int nf__ckpt_read_refine(rbuf *r, refine_state *rs, int64_t n_full);
int nf__ckpt_read_loading(rbuf *r, double *dh, nf_curve *notched, nf_curve *unnotched,
                          sample *s);

#endif

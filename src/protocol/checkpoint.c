/* checkpoint.c - the pure-shear test's checkpoints (checkpoint.h). */
#define _GNU_SOURCE /* st_mtim */
#include "protocol/checkpoint.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "netfrac/atomic_file.h"
#include "netfrac/clock.h"
#include "netfrac/status.h"
#include "netfrac/version.h"

const char *nf__ckpt_phase_name(int64_t phase) {
    return phase == PHASE_NOTCHED     ? "notched sample"
           : phase == PHASE_REFINE    ? "notched sample, locating h_c,"
           : phase == PHASE_UNNOTCHED ? "un-notched sample"
                                      : "none";
}

static uint64_t fnv1a(uint64_t h, const unsigned char *p, size_t n) {
    for (size_t i = 0; i < n; i++)
        h = (h ^ p[i]) * FNV_PRIME;
    return h;
}

/* A growing byte buffer (the reader, rbuf, is in checkpoint.h). */
typedef struct wbuf {
    unsigned char *p;
    size_t n, cap;
    int oom;
} wbuf;

static void w_raw(wbuf *w, const void *v, size_t n) {
    if (w->oom || n == 0) return;
    if (w->n + n > w->cap) {
        size_t cap = w->cap ? w->cap : 4096;
        while (cap < w->n + n)
            cap *= 2;
        unsigned char *p = realloc(w->p, cap);
        if (!p) {
            w->oom = 1;
            return;
        }
        w->p = p, w->cap = cap;
    }
    memcpy(w->p + w->n, v, n);
    w->n += n;
}
static void w_i64(wbuf *w, int64_t v) {
    w_raw(w, &v, sizeof v);
}
static void w_f64(wbuf *w, double v) {
    w_raw(w, &v, sizeof v);
}
static void w_arr(wbuf *w, const double *v, int64_t n) {
    w_raw(w, v, (size_t)n * sizeof *v);
}

static void r_raw(rbuf *r, void *v, size_t n) {
    if (r->bad || n > r->n - r->at) {
        r->bad = 1;
        return;
    }
    memcpy(v, r->p + r->at, n);
    r->at += n;
}
static int64_t r_i64(rbuf *r) {
    int64_t v = 0;
    r_raw(r, &v, sizeof v);
    return v;
}
static double r_f64(rbuf *r) {
    double v = 0.0;
    r_raw(r, &v, sizeof v);
    return v;
}
static void r_arr(rbuf *r, double *v, int64_t n) {
    if (n < 0 || (uint64_t)n > (r->n - r->at) / sizeof *v) {
        r->bad = 1;
        return;
    }
    r_raw(r, v, (size_t)n * sizeof *v);
}

static void w_stats(wbuf *w, const nf_solver_stats *st) {
    const int64_t i[9] = {st->load_steps,     st->newton_iterations, st->factorizations,
                          st->analyses,       st->shifted,           st->step_cuts,
                          st->saddle_escapes, st->attained,          st->marginal};
    const double t[5] = {st->t_assembly, st->t_factor, st->t_solve, st->t_linesearch,
                         st->t_total};
    for (int q = 0; q < 9; q++)
        w_i64(w, i[q]);
    for (int q = 0; q < 5; q++)
        w_f64(w, t[q]);
}
static void r_stats(rbuf *r, nf_solver_stats *st) {
    int64_t *i[9] = {&st->load_steps,     &st->newton_iterations, &st->factorizations,
                     &st->analyses,       &st->shifted,           &st->step_cuts,
                     &st->saddle_escapes, &st->attained,          &st->marginal};
    double *t[5] = {&st->t_assembly, &st->t_factor, &st->t_solve, &st->t_linesearch,
                    &st->t_total};
    for (int q = 0; q < 9; q++)
        *i[q] = r_i64(r);
    for (int q = 0; q < 5; q++)
        *t[q] = r_f64(r);
}

static void w_curve(wbuf *w, const nf_curve *c) {
    const int64_t n = c ? c->n : 0;
    w_i64(w, n);
    if (n == 0) return;
    w_arr(w, c->h, n), w_arr(w, c->force, n), w_arr(w, c->s, n);
    w_arr(w, c->stretch_max, n);
}
/* Into c (may be NULL: skipped). */
static int r_curve(rbuf *r, nf_curve *c) {
    const int64_t n = r_i64(r);
    if (r->bad || n < 0 || (uint64_t)n > (r->n - r->at) / (4 * sizeof(double))) {
        r->bad = 1;
        return NF_OK;
    }
    if (c) {
        c->n = 0;
        const unsigned char *base = r->p + r->at;
        for (int64_t k = 0; k < n; k++) {
            double v[4];
            for (int q = 0; q < 4; q++)
                memcpy(&v[q], base + ((size_t)q * (size_t)n + (size_t)k) * sizeof(double),
                       sizeof(double));
            NF_TRY(nf_curve_push(c, v[0], v[1], v[2], v[3]));
        }
    }
    r->at += (size_t)n * 4 * sizeof(double);
    return NF_OK;
}

static void w_sample(wbuf *w, const sample *s) {
    const int64_t n = s->sys->n_full;
    w_f64(w, s->h), w_f64(w, s->h_prev), w_f64(w, s->h_prev2);
    w_i64(w, s->have_prev), w_i64(w, s->have_prev2);
    w_i64(w, s->easy), w_i64(w, s->easy_prev);
    w_f64(w, s->U), w_f64(w, s->force), w_f64(w, s->stretch), w_f64(w, s->stretch_prev);
    w_i64(w, s->which), w_f64(w, s->coarse);
    w_stats(w, &s->st);
    w_f64(w, nf_newton_memory_get(s->nw));
    w_arr(w, s->x, n), w_arr(w, s->x_prev, n), w_arr(w, s->x_prev2, n);
    w_i64(w, s->have_tangent), w_arr(w, s->tangent, s->sys->n_free);
}
static void r_sample(rbuf *r, sample *s) {
    const int64_t n = s->sys->n_full;
    s->h = r_f64(r), s->h_prev = r_f64(r), s->h_prev2 = r_f64(r);
    s->have_prev = (int)r_i64(r), s->have_prev2 = (int)r_i64(r);
    s->easy = (int)r_i64(r), s->easy_prev = (int)r_i64(r);
    s->U = r_f64(r), s->force = r_f64(r), s->stretch = r_f64(r);
    s->stretch_prev = r_f64(r);
    s->which = r_i64(r), s->coarse = r_f64(r);
    r_stats(r, &s->st);
    nf_newton_memory_set(s->nw, r_f64(r));
    r_arr(r, s->x, n), r_arr(r, s->x_prev, n), r_arr(r, s->x_prev2, n);
    s->have_tangent = (int)r_i64(r), r_arr(r, s->tangent, s->sys->n_free);
}

/* The case a checkpoint belongs to: the caller's hash of every key that can
 * change the path (ck->case_hash; solver.threads: see puretest.h), the
 * netfrac version, and the strand table's size and modification time. */
int nf__ckpt_case_hash(const nf_case *c, uint64_t keys, uint64_t *out) {
    uint64_t h = keys;
    h = fnv1a(h, (const unsigned char *)NF_VERSION, strlen(NF_VERSION));
    /* a strand table edited since the checkpoint is another law: its size and
       modification time are part of the case */
    struct stat sb;
    if (c->table_path[0] && stat(c->table_path, &sb) == 0) {
        int64_t id[3] = {(int64_t)sb.st_size, (int64_t)sb.st_mtim.tv_sec,
                         (int64_t)sb.st_mtim.tv_nsec};
        h = fnv1a(h, (const unsigned char *)id, sizeof id);
    }
    *out = h;
    return NF_OK;
}

/* Write DIR/checkpoint.bin from the state of the run: the loading sample s,
 * the driver's step, and rs in phase 2. */
int nf__ckpt_write(ckpt *k, const nf_curve *unnotched_curve, double dh, const sample *s,
                   const refine_state *rs) {
    wbuf w = {0};
    w_raw(&w, CKPT_MAGIC, 8);
    w_i64(&w, CKPT_VERSION);
    w_i64(&w, (int64_t)k->hash);
    w_i64(&w, k->attempt), w_i64(&w, k->phase), w_i64(&w, k->n_notched);
    w_i64(&w, k->phase == PHASE_UNNOTCHED ? s->sys->n_full : 0);
    w_i64(&w, k->threads);
    w_i64(&w, 0); /* body bytes: below */
    w_f64(&w, k->wall_before + (nf_clock() - k->t_start));
    if (k->phase == PHASE_UNNOTCHED) {
        const nf_puretest_result *r = k->r;
        w_f64(&w, k->U0), w_f64(&w, k->s0);
        w_f64(&w, r->h_c), w_f64(&w, r->h_c_over_h0), w_f64(&w, r->h_c_rel_uncertainty);
        w_i64(&w, r->critical_strand), w_f64(&w, r->critical_x), w_f64(&w, r->critical_y);
        w_f64(&w, r->coarse_stretch_max);
        w_stats(&w, &r->notched_stats);
        w_f64(&w, k->h_crit);
        w_arr(&w, k->x_crit, k->n_notched);
    } else if (k->phase == PHASE_REFINE) {
        w_i64(&w, rs->it), w_i64(&w, rs->side);
        w_f64(&w, rs->a), w_f64(&w, rs->ra), w_f64(&w, rs->b), w_f64(&w, rs->rb);
        w_f64(&w, rs->fa_w), w_f64(&w, rs->fb_w);
        w_arr(&w, rs->xa, k->n_notched), w_arr(&w, rs->xb, k->n_notched);
    }
    w_f64(&w, dh);
    w_curve(&w, k->notched);
    w_curve(&w, k->phase == PHASE_UNNOTCHED ? unnotched_curve : NULL);
    w_sample(&w, s);
    if (w.oom) {
        free(w.p);
        return nf_error(NF_ENOMEM, "out of memory writing a checkpoint");
    }
    const int64_t body = (int64_t)(w.n - CKPT_HEADER);
    memcpy(w.p + CKPT_BODY_AT, &body, sizeof body);
    const uint64_t sum = fnv1a(FNV_BASIS, w.p, w.n);
    w_raw(&w, &sum, sizeof sum);
    if (w.oom) {
        free(w.p);
        return nf_error(NF_ENOMEM, "out of memory writing a checkpoint");
    }
    nf_atomic_file t;
    FILE *fp;
    int rc = nf_atomic_open(k->opt->dir, NF_CHECKPOINT_FILE, &t, &fp);
    if (rc < 0) {
        free(w.p);
        return rc;
    }
    int bad = fwrite(w.p, 1, w.n, fp) != w.n || fflush(fp) != 0;
    int e = errno;
    if (!bad && fsync(fileno(fp)) != 0) bad = 1, e = errno; /* whole after a crash */
    free(w.p);
    rc = nf_atomic_close(&t, fp);
    if (bad && rc >= 0)
        rc = nf_error(NF_EIO, "cannot write '%s': %s", t.final, strerror(e));
    if (rc >= 0) rc = nf_atomic_commit(&t);
    if (rc < 0) {
        /* renamed but the folder not flushed: the file is whole, keep it */
        if (!t.renamed) nf_atomic_discard(&t);
        return rc;
    }
    k->opt->written++;
    return NF_OK;
}

/* Read DIR/checkpoint.bin whole and check it: magic, version, size, checksum,
 * the case. *found = 0 when there is none. */
int nf__ckpt_read(const char *dir, uint64_t hash, int64_t max_attempt, ckpt_file *f,
                  int *found) {
    memset(f, 0, sizeof *f);
    *found = 0;
    if (snprintf(f->path, sizeof f->path, "%s/%s", dir, NF_CHECKPOINT_FILE) >=
        (int)sizeof f->path)
        return nf_error(NF_EINVAL, "--resume: the path '%s/%s' is too long", dir,
                        NF_CHECKPOINT_FILE);
    FILE *fp = fopen(f->path, "rb");
    if (!fp) {
        if (errno == ENOENT) return NF_OK;
        return nf_error(NF_EIO, "--resume: cannot read '%s': %s", f->path,
                        strerror(errno));
    }
    struct stat sb;
    int rc = NF_OK;
    if (fstat(fileno(fp), &sb) != 0 || !S_ISREG(sb.st_mode)) {
        rc = nf_error(NF_EINVAL, "--resume: '%s' is not a regular file", f->path);
        goto done;
    }
    if ((uint64_t)sb.st_size < CKPT_HEADER + 8) {
        rc = nf_error(NF_EINVAL,
                      "--resume: '%s' is truncated (%lld bytes, shorter than its "
                      "header): run without --resume to start over",
                      f->path, (long long)sb.st_size);
        goto done;
    }
    f->size = (size_t)sb.st_size;
    f->data = malloc(f->size);
    if (!f->data) {
        rc = nf_error(NF_ENOMEM, "--resume: out of memory reading '%s' (%lld bytes)",
                      f->path, (long long)sb.st_size);
        goto done;
    }
    if (fread(f->data, 1, f->size, fp) != f->size) {
        rc = nf_error(NF_EIO, "--resume: cannot read '%s'", f->path);
        goto done;
    }
    rbuf r = {f->data, CKPT_HEADER, 0, 0};
    char magic[8];
    r_raw(&r, magic, 8);
    if (memcmp(magic, CKPT_MAGIC, 8) != 0) {
        rc = nf_error(NF_EINVAL,
                      "--resume: '%s' is not a netfrac checkpoint (no magic number): "
                      "run without --resume to start over",
                      f->path);
        goto done;
    }
    const int64_t version = r_i64(&r);
    if (version != CKPT_VERSION) {
        rc = nf_error(NF_EINVAL,
                      "--resume: '%s' has format version %lld, this netfrac reads %d: "
                      "run without --resume to start over",
                      f->path, (long long)version, CKPT_VERSION);
        goto done;
    }
    const uint64_t h = (uint64_t)r_i64(&r);
    f->attempt = r_i64(&r), f->phase = r_i64(&r);
    f->n_notched = r_i64(&r), f->n_unnotched = r_i64(&r);
    f->threads = r_i64(&r), f->body = r_i64(&r), f->wall = r_f64(&r);
    if (f->body < 0 || (uint64_t)f->body != f->size - CKPT_HEADER - 8) {
        rc = nf_error(NF_EINVAL,
                      "--resume: '%s' is truncated or corrupt (%zu bytes; its header "
                      "says %lld): run without --resume to start over",
                      f->path, f->size, (long long)f->body + CKPT_HEADER + 8);
        goto done;
    }
    uint64_t sum;
    memcpy(&sum, f->data + f->size - 8, sizeof sum);
    if (fnv1a(FNV_BASIS, f->data, f->size - 8) != sum) {
        rc = nf_error(NF_EINVAL,
                      "--resume: '%s' is corrupt (checksum): run without --resume to "
                      "start over",
                      f->path);
        goto done;
    }
    if (h != hash) {
        rc = nf_error(NF_EINVAL,
                      "--resume: '%s' was written for another case (case hash %016llx, "
                      "this case %016llx; or by another netfrac version): resume with "
                      "the case file and --set options that wrote it, or run without "
                      "--resume to start over",
                      f->path, (unsigned long long)h, (unsigned long long)hash);
        goto done;
    }
    if (f->phase < PHASE_NOTCHED || f->phase > PHASE_UNNOTCHED || f->attempt < 0 ||
        f->attempt > max_attempt || f->n_notched <= 0 || f->n_unnotched < 0 ||
        !isfinite(f->wall) || f->wall < 0) {
        rc = nf_error(NF_EINVAL, "--resume: '%s' is corrupt (header fields out of range)",
                      f->path);
        goto done;
    }
    *found = 1;
done:
    fclose(fp);
    if (rc < 0) {
        free(f->data);
        f->data = NULL;
    }
    return rc;
}

/* The sample just built must be the one the checkpoint was written for. */
int nf__ckpt_same_size(const ckpt_file *f, const char *phase, int64_t want,
                       int64_t have) {
    if (want == have) return NF_OK;
    return nf_error(NF_EINVAL,
                    "--resume: '%s' was written for a %s sample of %lld coordinates, "
                    "this case builds %lld: run without --resume to start over",
                    f->path, phase, (long long)want, (long long)have);
}

int nf__ckpt_body_end(const ckpt_file *f, const rbuf *r) {
    if (!r->bad && r->at == r->n) return NF_OK;
    return nf_error(NF_EINVAL,
                    "--resume: '%s' is corrupt (its body does not fit this case's %s): "
                    "run without --resume to start over",
                    f->path, nf__ckpt_phase_name(f->phase));
}

int nf_checkpoint_remove(const char *dir) {
    char path[NF_PATH_MAX];
    if (snprintf(path, sizeof path, "%s/%s", dir, NF_CHECKPOINT_FILE) >= (int)sizeof path)
        return nf_error(NF_EIO, "the path '%s/%s' is too long", dir, NF_CHECKPOINT_FILE);
    if (unlink(path) != 0 && errno != ENOENT)
        return nf_error(NF_EIO, "cannot remove '%s': %s", path, strerror(errno));
    return NF_OK;
}

rbuf nf__ckpt_body(const ckpt_file *f) {
    rbuf r = {f ? f->data : NULL, f ? CKPT_HEADER + (size_t)f->body : 0, CKPT_HEADER, 0};
    return r;
}

int nf__ckpt_read_refine(rbuf *r, refine_state *rs, int64_t n_full) {
    const size_t bytes = (size_t)n_full * sizeof(double);
    rs->xa = malloc(bytes), rs->xb = malloc(bytes);
    if (!rs->xa || !rs->xb) return nf_error(NF_ENOMEM, "out of memory refining h_c");
    rs->it = r_i64(r), rs->side = r_i64(r);
    rs->a = r_f64(r), rs->ra = r_f64(r), rs->b = r_f64(r), rs->rb = r_f64(r);
    rs->fa_w = r_f64(r), rs->fb_w = r_f64(r);
    r_arr(r, rs->xa, n_full), r_arr(r, rs->xb, n_full);
    return NF_OK;
}

int nf__ckpt_read_loading(rbuf *r, double *dh, nf_curve *notched, nf_curve *unnotched,
                          sample *s) {
    *dh = r_f64(r);
    NF_TRY(r_curve(r, notched));
    NF_TRY(r_curve(r, unnotched));
    r_sample(r, s);
    return NF_OK;
}

void nf__ckpt_read_notched(rbuf *rb, nf_puretest_result *r, ckpt *k, double *x,
                           double *h) {
    k->U0 = r_f64(rb), k->s0 = r_f64(rb);
    r->h_c = r_f64(rb), r->h_c_over_h0 = r_f64(rb), r->h_c_rel_uncertainty = r_f64(rb);
    r->critical_strand = r_i64(rb), r->critical_x = r_f64(rb), r->critical_y = r_f64(rb);
    r->coarse_stretch_max = r_f64(rb);
    r_stats(rb, &r->notched_stats);
    *h = r_f64(rb);
    r_arr(rb, x, k->n_notched);
}

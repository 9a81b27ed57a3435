/* sweep_store.c - the records of a sweep: results.jsonl and results.csv
 * (sweep.h; the columns of results.h).
 *
 * Method. When a worker ends, its record (the varying keys, the case's
 * lattice and strand law, the results from its results.json, or its outcome
 * and the reason from the last line of its log) is formatted in memory and
 * appended to results.jsonl and then to results.csv, each with one write()
 * on an O_APPEND descriptor: a line is either whole or absent.
 * results.jsonl is the record:
 * at start a torn last line (no newline: a crash mid-write, which one write()
 * makes practically impossible) is cut off, the recorded ids are read, and
 * results.csv is rebuilt from the records (temporary + rename), so the two
 * files cannot drift apart even if the sweep was killed between the two
 * appends. No fsync: an OS crash may lose the last lines, and then those
 * cases simply run again.
 */
#define _GNU_SOURCE
#include "study/sweep_store.h"

#include "base/text.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "netfrac/io.h"
#include "netfrac/results.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"

#define REASON_MAX 400 /* longest failure reason kept in a record */

/* out = a b; 0 if it does not fit. */
int nf__sweep_join(char *out, size_t size, const char *a, const char *b) {
    return snprintf(out, size, "%s%s", a, b) < (int)size;
}

/* ---- records ------------------------------------------------------------------ */

/* The last non-empty line of a log, without the "netfrac: " prefixes. */
static void last_line(const char *path, char *out, size_t size) {
    char *text = nf_text_read_file(path, NULL);
    out[0] = '\0';
    if (!text) return;
    char *end = text + strlen(text);
    while (end > text && (end[-1] == '\n' || end[-1] == '\r' || end[-1] == ' '))
        *--end = '\0';
    char *start = end;
    while (start > text && start[-1] != '\n' && start[-1] != '\r')
        start--;
    if (!strncmp(start, "netfrac: ", 9)) start += 9;
    snprintf(out, size, "%s", start);
    free(text);
}

/* A value as it would read back: a number when the text is one. */
static int add_value(cJSON *o, const char *name, const char *text) {
    double v;
    if (nf__sweep_number(text, &v)) return cJSON_AddNumberToObject(o, name, v) != NULL;
    return cJSON_AddStringToObject(o, name, text) != NULL;
}

/* The record of a finished case: NULL on out of memory. exit_status as from
 * waitpid. */
cJSON *nf__sweep_record(const nf_sweep *sw, int64_t index, const char *case_dir,
                        int exit_status, double wall) {
    const char *values[NF_SWEEP_MAX_AXES];
    char path[NF_PATH_MAX], reason[REASON_MAX], outcome[64];
    nf_case c;
    nf_strand *s = NULL;
    nf_strand_info in;
    nf_strand_params sp;
    int oom = 0;
    cJSON *res_root = NULL;
    const cJSON *res = NULL;
    memset(&in, 0, sizeof in);
    in.f_f = in.L_f = in.L0 = in.K1 = in.K2 = in.U_strand = NAN;
    if (nf_sweep_case(sw, index, &c, values) >= 0) {
        nf_case_strand_params(&c, &sp);
        if (nf_strand_create(&sp, &s) >= 0) nf_strand_get_info(s, &in);
        nf_strand_destroy(&s);
    }
    reason[0] = '\0';
    snprintf(outcome, sizeof outcome, "none");
    int status_ok = 0;
    if (WIFEXITED(exit_status) && WEXITSTATUS(exit_status) == 0) {
        char *text = nf__sweep_join(path, sizeof path, case_dir, "/results.json")
                         ? nf_text_read_file(path, NULL)
                         : NULL;
        res_root = text ? cJSON_Parse(text) : NULL;
        free(text);
        res = cJSON_GetObjectItemCaseSensitive(res_root, NF_RESULTS_BLOCK);
        const cJSON *oc =
            cJSON_GetObjectItemCaseSensitive(res, nf_result_name(NF_RESULT_OUTCOME));
        if (cJSON_IsString(oc)) {
            snprintf(outcome, sizeof outcome, "%s", oc->valuestring);
            const cJSON *m =
                cJSON_GetObjectItemCaseSensitive(res, nf_result_name(NF_RESULT_MESSAGE));
            if (cJSON_IsString(m)) snprintf(reason, sizeof reason, "%s", m->valuestring);
            status_ok = 1;
        } else {
            snprintf(outcome, sizeof outcome, "error");
            snprintf(reason, sizeof reason,
                     "the run exited 0 but its results.json is missing or unreadable");
            res = NULL;
        }
    } else {
        if (nf__sweep_join(path, sizeof path, case_dir, "/log.txt"))
            last_line(path, reason, sizeof reason);
        /* a worker ended by a signal, or that caught SIGINT / SIGTERM, wrote its
           checkpoint and exited 128 + the signal (netfrac run) */
        const int code0 = WIFEXITED(exit_status) ? WEXITSTATUS(exit_status) : -1;
        const int signo = WIFSIGNALED(exit_status) ? WTERMSIG(exit_status)
                          : code0 == 128 + SIGINT  ? SIGINT
                          : code0 == 128 + SIGTERM ? SIGTERM
                                                   : 0;
        if (signo) {
            snprintf(outcome, sizeof outcome, "killed");
            char sig[REASON_MAX];
            snprintf(sig, sizeof sig, "killed by signal %d (%s)%s%.300s", signo,
                     strsignal(signo), reason[0] ? "; last output: " : "", reason);
            snprintf(reason, sizeof reason, "%s", sig);
        } else {
            int code = WIFEXITED(exit_status) ? WEXITSTATUS(exit_status) : -1;
            size_t l = strcspn(reason, ":");
            if (code == 3 && reason[l] == ':' && l < sizeof outcome) {
                /* no answer: "<outcome>: <message>" */
                snprintf(outcome, sizeof outcome, "%.*s", (int)l, reason);
                const char *rest = reason + l + 1;
                while (*rest == ' ')
                    rest++;
                memmove(reason, rest, strlen(rest) + 1);
            } else {
                snprintf(outcome, sizeof outcome, "%s",
                         code == 3     ? "no answer"
                         : code == 2   ? "invalid input"
                         : code == 127 ? "exec failed"
                                       : "error");
                if (!strncmp(reason, "error: ", 7))
                    memmove(reason, reason + 7, strlen(reason + 7) + 1);
            }
            if (!reason[0])
                snprintf(reason, sizeof reason, "exit code %d, no message", code);
        }
    }
    cJSON *r = cJSON_CreateObject();
    if (!r) goto oom;
    const nf_sweep_outcome o = {sw->ids[index], status_ok, wall, outcome, reason};
    nf_sweep_record_head(r, &o, &oom);
    for (int a = 0; a < sw->n_axes; a++)
        oom |= !add_value(r, sw->axes[a].key, values[a]);
    nf_sweep_record_tail(r, &c, &in, res, &o, &oom);
    cJSON_Delete(res_root);
    if (oom) {
        cJSON_Delete(r);
        return NULL;
    }
    return r;
oom:
    cJSON_Delete(res_root);
    return NULL;
}

static void sb_put(nf__sweep_buf *b, const char *text, size_t len) {
    if (b->oom) return;
    if (b->n + len + 1 > b->cap) {
        size_t cap = b->cap ? 2 * b->cap : 1024;
        while (cap < b->n + len + 1)
            cap *= 2;
        char *s = realloc(b->s, cap);
        if (!s) {
            b->oom = 1;
            return;
        }
        b->s = s, b->cap = cap;
    }
    memcpy(b->s + b->n, text, len);
    b->n += len;
    b->s[b->n] = '\0';
}
static void sb_str(nf__sweep_buf *b, const char *text) {
    sb_put(b, text, strlen(text));
}

static void csv_cell(nf__sweep_buf *b, const char *text) {
    if (!strpbrk(text, ",\"\n\r")) {
        sb_str(b, text);
        return;
    }
    sb_put(b, "\"", 1);
    for (const char *p = text; *p; p++) {
        if (*p == '"') sb_put(b, "\"", 1);
        sb_put(b, p, 1);
    }
    sb_put(b, "\"", 1);
}

static void csv_item(nf__sweep_buf *b, const cJSON *it) {
    char num[64];
    if (cJSON_IsNumber(it)) {
        double v = it->valuedouble;
        snprintf(num, sizeof num, "%.15g", v);
        if (strtod(num, NULL) != v) snprintf(num, sizeof num, "%.17g", v);
        sb_str(b, num);
    } else if (cJSON_IsString(it)) {
        csv_cell(b, it->valuestring);
    } else if (cJSON_IsBool(it)) {
        sb_str(b, cJSON_IsTrue(it) ? "true" : "false");
    } /* null, missing: empty */
}

/* The varying keys come after id and status, before NF_COLUMN_LATTICE. */
static void csv_header(const nf_sweep *sw, nf__sweep_buf *b) {
    for (int j = 0; j < NF_COLUMN_COUNT; j++) {
        for (int a = 0; j == NF_COLUMN_LATTICE && a < sw->n_axes; a++) {
            sb_str(b, ",");
            csv_cell(b, sw->axes[a].key);
        }
        if (j) sb_str(b, ",");
        sb_str(b, nf_sweep_column_name((nf_column_id)j));
    }
    sb_str(b, "\n");
}

void nf__sweep_csv_row(const nf_sweep *sw, const cJSON *r, nf__sweep_buf *b) {
    for (int j = 0; j < NF_COLUMN_COUNT; j++) {
        for (int a = 0; j == NF_COLUMN_LATTICE && a < sw->n_axes; a++) {
            sb_str(b, ",");
            csv_item(b, cJSON_GetObjectItemCaseSensitive(r, sw->axes[a].key));
        }
        if (j) sb_str(b, ",");
        csv_item(b, cJSON_GetObjectItemCaseSensitive(
                        r, nf_sweep_column_name((nf_column_id)j)));
    }
    sb_str(b, "\n");
}

/* One write() of a whole line (O_APPEND: lines never interleave or tear). */
int nf__sweep_append(int fd, const char *path, const char *line, size_t len) {
    ssize_t w;
    do {
        w = write(fd, line, len);
    } while (w < 0 && errno == EINTR);
    if (w < 0 || (size_t)w != len) {
        int e = w < 0 ? errno : ENOSPC;
        return nf_error(NF_EIO, "cannot append to '%s': %s", path, strerror(e));
    }
    return NF_OK;
}

/* ---- resuming ------------------------------------------------------------------- */

int nf__sweep_is_recorded(const nf__sweep_recorded *r, const char *id) {
    return r->n > 0 &&
           bsearch(id, r->ids, (size_t)r->n, sizeof *r->ids, nf__sweep_cmp_id) != NULL;
}

static int record_add(nf__sweep_recorded *r, const char *id) {
    if (r->n == r->cap) {
        int64_t cap = r->cap ? 2 * r->cap : 256;
        void *p = realloc(r->ids, (size_t)cap * sizeof *r->ids);
        if (!p) return 0;
        r->ids = p, r->cap = cap;
    }
    snprintf(r->ids[r->n++], NF_SWEEP_ID_LEN + 1, "%s", id);
    return 1;
}

/* The last line of each id in results.jsonl: sorted by id (then by line, the
 * last of an id kept), bsearch by id. */
typedef struct id_line {
    char id[NF_SWEEP_ID_LEN + 1];
    int64_t line;
} id_line;

static int cmp_id_line(const void *a, const void *b) {
    const id_line *x = a, *y = b;
    int c = strcmp(x->id, y->id);
    return c ? c : (x->line > y->line) - (x->line < y->line);
}

static int64_t last_line_of(const id_line *v, int64_t n, const char *id) {
    id_line key;
    snprintf(key.id, sizeof key.id, "%s", id);
    int64_t lo = 0, hi = n; /* the first entry with an id > id */
    while (lo < hi) {
        int64_t mid = lo + (hi - lo) / 2;
        if (strcmp(v[mid].id, key.id) <= 0)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo > 0 && !strcmp(v[lo - 1].id, id) ? v[lo - 1].line : -1;
}

/* Replace path by text (a temporary file in the same directory, renamed over
 * it: never half-written, and a symbolic link is replaced, not followed). */
static int write_atomic(const char *path, const char *text, size_t len) {
    char tmp[NF_PATH_MAX];
    int fd = nf__sweep_join(tmp, sizeof tmp, path, ".XXXXXX")
                 ? mkstemp(tmp)
                 : (errno = ENAMETOOLONG, -1);
    if (fd < 0) return nf_error(NF_EIO, "cannot write '%s': %s", path, strerror(errno));
    fchmod(fd, 0644);
    int rc = len ? nf__sweep_append(fd, tmp, text, len) : NF_OK;
    if (rc >= 0 && fsync(fd) != 0) /* whole after a crash */
        rc = nf_error(NF_EIO, "cannot write '%s': %s", path, strerror(errno));
    if (close(fd) != 0 && rc >= 0) rc = nf_error(NF_EIO, "cannot write '%s'", path);
    if (rc >= 0 && rename(tmp, path) != 0)
        rc = nf_error(NF_EIO, "cannot rename '%s' to '%s': %s", tmp, path,
                      strerror(errno));
    if (rc < 0) {
        unlink(tmp);
        return rc;
    }
    /* the rename itself persists: flush the folder */
    char dir[NF_PATH_MAX];
    snprintf(dir, sizeof dir, "%s", path);
    char *slash = strrchr(dir, '/');
    if (slash) *slash = '\0';
    int dfd = open(slash ? dir : ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd < 0 || (fsync(dfd) != 0 && errno != EINVAL))
        rc = nf_error(NF_EIO, "cannot flush the folder of '%s': %s", path,
                      strerror(errno));
    if (dfd >= 0) close(dfd);
    return rc;
}

/* The id of a record line and whether its status is "ok" (0: no id). */
static int record_id(const cJSON *r, const char **id, int *ok) {
    const cJSON *i =
        cJSON_GetObjectItemCaseSensitive(r, nf_sweep_column_name(NF_COLUMN_ID));
    const cJSON *st =
        cJSON_GetObjectItemCaseSensitive(r, nf_sweep_column_name(NF_COLUMN_STATUS));
    if (!cJSON_IsString(i) || strlen(i->valuestring) != NF_SWEEP_ID_LEN) return 0;
    *id = i->valuestring;
    *ok = cJSON_IsString(st) && !strcmp(st->valuestring, "ok");
    return 1;
}

/* Read DIR/results.jsonl, collect the ids recorded ok (rec: skipped on
 * resume) and rebuild DIR/results.csv from it. A case of this sweep whose
 * last line says it failed (and that is not also recorded ok) is run again
 * (*retried counts them); its failure line stays until a later line of the
 * same case supersedes it (the rerun's, appended), and superseded failure
 * lines go here, so that after a sweep that ends (nf_sweep_run calls this
 * again) every case keeps one final line. A torn last line is cut.
 * results.jsonl is rewritten (atomically) only when a line goes. */
int nf__sweep_load_records(const nf_sweep *sw, const char *jsonl, const char *csv,
                           nf__sweep_recorded *rec, int64_t *ignored, int64_t *retried) {
    size_t size = 0;
    nf__sweep_buf out = {0}, kept = {0};
    nf__sweep_recorded mine = {0};
    id_line *last = NULL;
    int64_t n_last = 0, cap_last = 0;
    int rc = NF_OK, changed = 0;
    *ignored = *retried = 0;
    char *text = nf_text_read_file(jsonl, &size);
    if (!text && errno != ENOENT)
        return nf_error(NF_EIO, "cannot read '%s': %s", jsonl, strerror(errno));
    if (text && size > 0 && text[size - 1] != '\n') { /* torn by a kill */
        char *nl = strrchr(text, '\n');
        text[nl ? (size_t)(nl - text + 1) : 0] = '\0';
        changed = 1;
    }
    /* this sweep's ids, sorted */
    for (int64_t i = 0; i < sw->n_cases; i++)
        if (!record_add(&mine, sw->ids[i])) goto oom;
    if (mine.n > 0) qsort(mine.ids, (size_t)mine.n, sizeof *mine.ids, nf__sweep_cmp_id);
    /* pass 1: the ids recorded ok, and the last line of every id */
    int64_t lineno = 0;
    for (char *line = text; line && *line; lineno++) {
        char *nl = strchr(line, '\n');
        if (nl) *nl = '\0';
        cJSON *r = line[0] ? cJSON_Parse(line) : NULL;
        const char *id;
        int ok;
        if (record_id(r, &id, &ok)) {
            if (n_last == cap_last) {
                int64_t cap = cap_last ? 2 * cap_last : 256;
                void *p = realloc(last, (size_t)cap * sizeof *last);
                if (!p) {
                    cJSON_Delete(r);
                    goto oom;
                }
                last = p, cap_last = cap;
            }
            snprintf(last[n_last].id, sizeof last[n_last].id, "%s", id);
            last[n_last++].line = lineno;
            if (ok && !record_add(rec, id)) {
                cJSON_Delete(r);
                goto oom;
            }
        }
        cJSON_Delete(r);
        if (nl) *nl = '\n';
        line = nl ? nl + 1 : NULL;
    }
    if (rec->n > 0) qsort(rec->ids, (size_t)rec->n, sizeof *rec->ids, nf__sweep_cmp_id);
    if (n_last > 0) qsort(last, (size_t)n_last, sizeof *last, cmp_id_line);
    /* pass 2: the lines kept, and results.csv from them */
    csv_header(sw, &out);
    lineno = 0;
    for (char *line = text; line && *line; lineno++) {
        char *nl = strchr(line, '\n');
        if (nl) *nl = '\0';
        cJSON *r = line[0] ? cJSON_Parse(line) : NULL;
        const char *id;
        int ok, keep = 1;
        if (record_id(r, &id, &ok)) {
            if (!ok && (nf__sweep_is_recorded(rec, id) ||
                        last_line_of(last, n_last, id) > lineno)) {
                keep = 0; /* a failure superseded by a later line of its case */
            } else {
                if (!ok && nf__sweep_is_recorded(&mine, id)) (*retried)++; /* run again */
                nf__sweep_csv_row(sw, r, &out);
            }
        } else if (line[0]) {
            (*ignored)++; /* left as it is, not used */
        }
        cJSON_Delete(r);
        if (keep) {
            sb_put(&kept, line, strlen(line));
            sb_put(&kept, "\n", 1);
        } else {
            changed = 1;
        }
        line = nl ? nl + 1 : NULL;
    }
    if (out.oom || kept.oom) goto oom;
    /* results.jsonl first: results.csv is always rebuilt from it */
    if (changed && (rc = write_atomic(jsonl, kept.s ? kept.s : "", kept.n)) < 0)
        goto done;
    rc = write_atomic(csv, out.s, out.n);
    goto done;
oom:
    rc = nf_error(NF_ENOMEM, "reading '%s': out of memory", jsonl);
done:
    free(text);
    free(out.s);
    free(kept.s);
    free(mine.ids);
    free(last);
    return rc;
}

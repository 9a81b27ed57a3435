/* sweep_pool.c - the cases of a sweep run as parallel worker processes
 * (nf_sweep_run, sweep.h).
 *
 * Method. nf_sweep_run() keeps up to `jobs` workers busy. A worker is the
 * program itself (fork + execv: `netfrac run input.ini --out DIR/cases/ID`),
 * so a crash or a runaway case cannot take the sweep down, and its
 * stdout/stderr go to DIR/cases/ID/log.txt. On Linux a worker is sent SIGTERM
 * if the sweep dies (PR_SET_PDEATHSIG), so a killed sweep leaves no orphans.
 * When a worker ends, its record is appended by sweep_store.c.
 *
 * Only the parent writes the result files; an flock() on DIR/.sweep.lock
 * keeps a second sweep out of the same directory.
 */
#define _GNU_SOURCE
#include "netfrac/sweep.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

#include "netfrac/clock.h"
#include "netfrac/io.h"
#include "netfrac/puretest.h" /* NF_CHECKPOINT_FILE, which a worker resumes from */
#include "netfrac/results.h"
#include "netfrac/status.h"
#include "study/sweep_store.h"

/* ---- workers ------------------------------------------------------------------- */

/* qsort_r order of case indices: by id, then by index. */
static int cmp_index_by_id(const void *a, const void *b, void *ctx) {
    const nf_sweep *sw = ctx;
    int64_t i = *(const int64_t *)a, j = *(const int64_t *)b;
    int c = strcmp(sw->ids[i], sw->ids[j]);
    return c ? c : (i > j) - (i < j);
}

static volatile sig_atomic_t stop_signal;
static void on_stop(int sig) {
    stop_signal = sig;
}

typedef struct worker {
    pid_t pid; /* 0: free */
    int64_t index;
    double t_start;
} worker;

/* Remove the files (not directories) of a case directory but its
 * checkpoint (left by a worker that was stopped, or that failed after
 * writing one: the rerun resumes from it; the case id is the hash of the
 * case, so it is the same case). A file that cannot be removed is an error
 * (it would mix with the rerun). */
static int clear_dir(const char *dir) {
    DIR *d = opendir(dir);
    if (!d) return nf_error(NF_EIO, "cannot read '%s': %s", dir, strerror(errno));
    struct dirent *e;
    char p[NF_PATH_MAX];
    int rc = NF_OK;
    while (rc >= 0 && (e = readdir(d))) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        if (!strcmp(e->d_name, NF_CHECKPOINT_FILE)) continue;
        if (snprintf(p, sizeof p, "%s/%s", dir, e->d_name) >= (int)sizeof p) continue;
        struct stat st;
        if (lstat(p, &st) == 0 && !S_ISDIR(st.st_mode) && unlink(p) != 0 &&
            errno != ENOENT)
            rc = nf_error(NF_EIO, "cannot remove '%s': %s", p, strerror(errno));
    }
    closedir(d);
    return rc;
}

static int launch(const nf_sweep *sw, const nf_sweep_options *opt, int64_t index,
                  worker *w) {
    char dir[NF_PATH_MAX], ini[NF_PATH_MAX], log[NF_PATH_MAX], threads[64], nthr[32];
    if (snprintf(dir, sizeof dir, "%s/cases/%s", opt->out_dir, sw->ids[index]) >=
        (int)sizeof dir - 16)
        return nf_error(NF_EIO, "output path '%s' too long", opt->out_dir);
    NF_TRY(nf_io_mkdir_p(dir));
    NF_TRY(clear_dir(dir));
    /* the worker's folder: netfrac run's (its set goes beside input.ini) */
    NF_TRY(nf_io_set_adopt(dir, "run"));
    if (!nf__sweep_join(ini, sizeof ini, dir, "/input.ini") ||
        !nf__sweep_join(log, sizeof log, dir, "/log.txt"))
        return nf_error(NF_EIO, "output path '%s' too long", dir);
    int inifd = open(ini, O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0644);
    FILE *fp = inifd >= 0 ? fdopen(inifd, "w") : NULL;
    if (!fp) {
        int e = errno;
        if (inifd >= 0) close(inifd);
        return nf_error(NF_EIO, "cannot write '%s': %s", ini, strerror(e));
    }
    int rc = nf_sweep_case_ini(sw, index, fp);
    if (fclose(fp) != 0 && rc >= 0)
        rc = nf_error(NF_EIO, "cannot write '%s': %s", ini, strerror(errno));
    if (rc < 0) return rc;
    int logfd = open(log, O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (logfd < 0) return nf_error(NF_EIO, "cannot write '%s': %s", log, strerror(errno));
    int pass_threads = opt->threads_per_case > 0 && !sw->sets_threads;
    snprintf(threads, sizeof threads, "solver.threads=%d", opt->threads_per_case);
    snprintf(nthr, sizeof nthr, "%d", opt->threads_per_case);
    /* --resume only from the checkpoint of a worker stopped earlier (only
       the CHOLMOD backend writes them; PETSc cases refuse --resume) */
    char ckpt[NF_PATH_MAX];
    const int resume = nf__sweep_join(ckpt, sizeof ckpt, dir, "/" NF_CHECKPOINT_FILE) &&
                       access(ckpt, F_OK) == 0;
    char *argv[9];
    int na = 0;
    argv[na++] = (char *)opt->program, argv[na++] = "run", argv[na++] = ini;
    argv[na++] = "--out", argv[na++] = dir;
    if (resume) argv[na++] = "--resume";
    if (pass_threads) argv[na++] = "--set", argv[na++] = threads;
    argv[na] = NULL;
    pid_t parent = getpid();
    pid_t pid = fork();
    if (pid < 0) {
        close(logfd);
        return nf_error(NF_EIO, "cannot start a worker: fork: %s", strerror(errno));
    }
    if (pid == 0) { /* the worker */
#ifdef __linux__
        prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (getppid() != parent) _exit(128 + SIGTERM); /* the sweep died already */
#endif
        (void)parent;
        signal(SIGINT, SIG_DFL);
        signal(SIGTERM, SIG_DFL);
        int devnull = open("/dev/null", O_RDONLY);
        if (devnull >= 0) dup2(devnull, STDIN_FILENO);
        dup2(logfd, STDOUT_FILENO);
        dup2(logfd, STDERR_FILENO);
        if (pass_threads && !getenv("OMP_NUM_THREADS"))
            setenv("OMP_NUM_THREADS", nthr, 1);
        execv(opt->program, argv);
        dprintf(STDERR_FILENO, "netfrac: error: cannot run '%s': %s\n", opt->program,
                strerror(errno));
        _exit(127);
    }
    close(logfd);
    w->pid = pid;
    w->index = index;
    w->t_start = nf_clock();
    return NF_OK;
}

/* Record a finished worker in both files. */
static int finish(const nf_sweep *sw, const nf_sweep_options *opt, const worker *w,
                  int status, int fd_jsonl, int fd_csv, const char *jsonl,
                  const char *csv, int *failed, char *outcome, size_t outcome_size) {
    char dir[NF_PATH_MAX];
    snprintf(dir, sizeof dir, "%s/cases/%s", opt->out_dir, sw->ids[w->index]);
    cJSON *r = nf__sweep_record(sw, w->index, dir, status, nf_clock() - w->t_start);
    if (!r)
        return nf_error(NF_ENOMEM, "recording case %s: out of memory", sw->ids[w->index]);
    const cJSON *st =
        cJSON_GetObjectItemCaseSensitive(r, nf_sweep_column_name(NF_COLUMN_STATUS));
    const cJSON *oc =
        cJSON_GetObjectItemCaseSensitive(r, nf_sweep_column_name(NF_COLUMN_OUTCOME));
    *failed = !(cJSON_IsString(st) && !strcmp(st->valuestring, "ok"));
    snprintf(outcome, outcome_size, "%s", cJSON_IsString(oc) ? oc->valuestring : "?");
    char *line = cJSON_PrintUnformatted(r);
    nf__sweep_buf row = {0};
    nf__sweep_csv_row(sw, r, &row);
    cJSON_Delete(r);
    int rc = NF_OK;
    if (!line || row.oom) {
        rc = nf_error(NF_ENOMEM, "recording case %s: out of memory", sw->ids[w->index]);
    } else {
        size_t n = strlen(line);
        char *l2 = realloc(line, n + 2);
        if (!l2) {
            rc = nf_error(NF_ENOMEM, "recording case %s: out of memory",
                          sw->ids[w->index]);
        } else {
            line = l2;
            line[n] = '\n', line[n + 1] = '\0';
            rc = nf__sweep_append(fd_jsonl, jsonl, line, n + 1);
            if (rc >= 0) rc = nf__sweep_append(fd_csv, csv, row.s, row.n);
        }
    }
    cJSON_free(line);
    free(row.s);
    return rc;
}

/* NF_OK if path does not exist or is a regular file; a symbolic link (or a
 * directory, device, ...) is refused, not followed or replaced. */
static int regular_or_absent(const char *path) {
    struct stat st;
    if (lstat(path, &st) != 0)
        return errno == ENOENT
                   ? NF_OK
                   : nf_error(NF_EIO, "cannot stat '%s': %s", path, strerror(errno));
    if (S_ISLNK(st.st_mode))
        return nf_error(NF_EIO,
                        "'%s' is a symbolic link: a sweep writes its results only to "
                        "regular files and does not follow links; remove the link or "
                        "choose another --out",
                        path);
    if (!S_ISREG(st.st_mode))
        return nf_error(NF_EIO,
                        "'%s' is not a regular file; remove it or choose another --out",
                        path);
    return NF_OK;
}

/* The state of a running sweep: its files, its queue and its workers. */
typedef struct pool {
    const nf_sweep *sw;
    const nf_sweep_options *opt;
    char jsonl[NF_PATH_MAX], csv[NF_PATH_MAX], lock[NF_PATH_MAX];
    int fd_lock, fd_jsonl, fd_csv; /* -1: not open */
    nf__sweep_recorded rec;        /* the ids recorded ok: skipped */
    int64_t *queue, n_queue;       /* case indices to run */
    worker *w;                     /* size opt->jobs */
    int running;
    int handlers; /* 1: on_stop is installed, old_int and old_term kept */
    struct sigaction old_int, old_term;
} pool;

/* The output folder claimed for the sweep, its cases folder made, and its
 * lock taken. On failure nothing is held. */
static int take_folder(pool *p) {
    const nf_sweep_options *opt = p->opt;
    char cases[NF_PATH_MAX];
    int rc;
    if (snprintf(cases, sizeof cases, "%s/cases", opt->out_dir) >= (int)sizeof cases)
        return nf_error(NF_EIO, "output path '%s' too long", opt->out_dir);
    if (!nf__sweep_join(p->jsonl, sizeof p->jsonl, opt->out_dir, "/results.jsonl") ||
        !nf__sweep_join(p->csv, sizeof p->csv, opt->out_dir, "/results.csv") ||
        !nf__sweep_join(p->lock, sizeof p->lock, opt->out_dir, "/.sweep.lock"))
        return nf_error(NF_EIO, "output path '%s' too long", opt->out_dir);
    nf_io_set own; /* a folder of other files is refused; the manifest stays */
    NF_TRY(nf_io_set_claim(&own, opt->out_dir, "sweep"));
    NF_TRY(nf_io_mkdir_p(cases));
    if ((rc = regular_or_absent(p->lock)) < 0) return rc;
    p->fd_lock = open(p->lock, O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (p->fd_lock < 0)
        return nf_error(NF_EIO, "cannot create '%s': %s", p->lock, strerror(errno));
    if (flock(p->fd_lock, LOCK_EX | LOCK_NB) != 0) {
        close(p->fd_lock);
        p->fd_lock = -1;
        return nf_error(NF_EIO, "another sweep is running in '%s' (lock '%s' is held)",
                        opt->out_dir, p->lock);
    }
    return NF_OK;
}

/* The records read back (results.csv rebuilt) and both files opened for
 * appending; the results are written only to regular files, never through a
 * link. */
static int open_records(pool *p, nf_sweep_summary *sum) {
    int rc;
    if ((rc = regular_or_absent(p->jsonl)) < 0 || (rc = regular_or_absent(p->csv)) < 0)
        return rc;
    rc = nf__sweep_load_records(p->sw, p->jsonl, p->csv, &p->rec, &sum->ignored_lines,
                                &sum->retried);
    if (rc < 0) return rc;
    p->fd_jsonl =
        open(p->jsonl, O_WRONLY | O_APPEND | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    p->fd_csv =
        open(p->csv, O_WRONLY | O_APPEND | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (p->fd_jsonl < 0 || p->fd_csv < 0)
        return nf_error(NF_EIO, "cannot open '%s' for appending: %s",
                        p->fd_jsonl < 0 ? p->jsonl : p->csv, strerror(errno));
    return NF_OK;
}

/* The queue: the first occurrence of every id not yet recorded; the counts
 * of duplicates and skipped cases; the worker slots. */
static int make_queue(pool *p, nf_sweep_summary *sum) {
    const nf_sweep *sw = p->sw;
    p->queue = malloc((size_t)sw->n_cases * sizeof *p->queue);
    p->w = calloc((size_t)p->opt->jobs, sizeof *p->w);
    int64_t *order = malloc((size_t)sw->n_cases * sizeof *order);
    unsigned char *first = calloc((size_t)sw->n_cases, 1);
    if (!p->queue || !p->w || !order || !first) {
        free(order), free(first);
        return nf_error(NF_ENOMEM, "sweep: out of memory");
    }
    for (int64_t i = 0; i < sw->n_cases; i++)
        order[i] = i;
    qsort_r(order, (size_t)sw->n_cases, sizeof *order, cmp_index_by_id, (void *)sw);
    for (int64_t j = 0; j < sw->n_cases; j++) /* sorted by (id, index) */
        if (j == 0 || strcmp(sw->ids[order[j]], sw->ids[order[j - 1]]))
            first[order[j]] = 1;
    sum->total = sw->n_unique;
    for (int64_t i = 0; i < sw->n_cases; i++) {
        if (!first[i])
            sum->duplicates++;
        else if (nf__sweep_is_recorded(&p->rec, sw->ids[i]))
            sum->skipped++;
        else
            p->queue[p->n_queue++] = i;
    }
    free(order), free(first);
    return NF_OK;
}

/* Stop on SIGINT / SIGTERM: no SA_RESTART, so waitpid() returns EINTR. */
static void catch_stop(pool *p) {
    struct sigaction sa;
    stop_signal = 0;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &p->old_int);
    sigaction(SIGTERM, &sa, &p->old_term);
    p->handlers = 1;
}

/* Keep up to jobs workers busy until the queue is done or a stop signal
 * came; record each finished case and report progress. */
static int run_queue(pool *p, nf_sweep_summary *sum, double t0) {
    const nf_sweep *sw = p->sw;
    const nf_sweep_options *opt = p->opt;
    char outcome[64];
    int64_t next = 0;
    int rc = NF_OK;
    nf_sweep_progress pr = {sum->total, sum->skipped, 0, 0, 0.0, -1.0, NULL, NULL};
    if (opt->progress) opt->progress(opt->ctx, &pr);
    while ((next < p->n_queue || p->running > 0) && !stop_signal) {
        while (next < p->n_queue && p->running < opt->jobs && !stop_signal) {
            int slot = 0;
            while (p->w[slot].pid)
                slot++;
            rc = launch(sw, opt, p->queue[next], &p->w[slot]);
            if (rc < 0) return rc;
            next++, p->running++;
        }
        int status;
        pid_t pid = waitpid(-1, &status, 0);
        if (pid < 0) {
            if (errno == EINTR) continue;
            return nf_error(NF_EINTERNAL, "sweep: waitpid: %s", strerror(errno));
        }
        int slot = -1;
        for (int j = 0; j < opt->jobs; j++)
            if (p->w[j].pid == pid) slot = j;
        if (slot < 0) continue; /* not ours */
        if (stop_signal) {      /* a Ctrl-C reaches the workers too: not a result */
            p->w[slot].pid = 0;
            p->running--;
            break;
        }
        int failed = 0;
        rc = finish(sw, opt, &p->w[slot], status, p->fd_jsonl, p->fd_csv, p->jsonl,
                    p->csv, &failed, outcome, sizeof outcome);
        p->w[slot].pid = 0;
        p->running--;
        if (rc < 0) return rc;
        sum->run++;
        if (failed)
            sum->failed++;
        else
            sum->ok++;
        pr.recorded = sum->skipped + sum->run;
        pr.failed = sum->failed;
        pr.running = p->running;
        pr.elapsed_s = nf_clock() - t0;
        pr.eta_s = pr.elapsed_s / (double)sum->run * (double)(p->n_queue - sum->run);
        pr.id = sw->ids[p->w[slot].index];
        pr.outcome = outcome;
        if (opt->progress) opt->progress(opt->ctx, &pr);
    }
    if (stop_signal) sum->interrupted = 1;
    return rc;
}

/* The end of a sweep, whatever stopped it: the workers still running are
 * stopped (interrupt or error; nothing recorded), the handlers restored, the
 * files closed; a sweep that ended drops the failure lines its reruns
 * superseded (each case one final line), under the lock, which then goes. */
static int close_pool(pool *p, nf_sweep_summary *sum, int rc) {
    const int jobs = p->opt->jobs;
    if (p->w)
        for (int j = 0; j < jobs; j++)
            if (p->w[j].pid) kill(p->w[j].pid, SIGTERM);
    if (p->w)
        for (int j = 0; j < jobs; j++)
            if (p->w[j].pid) {
                while (waitpid(p->w[j].pid, NULL, 0) < 0 && errno == EINTR) {
                }
                p->w[j].pid = 0;
            }
    if (p->handlers) {
        sigaction(SIGINT, &p->old_int, NULL);
        sigaction(SIGTERM, &p->old_term, NULL);
    }
    if (p->fd_jsonl >= 0) close(p->fd_jsonl);
    if (p->fd_csv >= 0) close(p->fd_csv);
    if (rc >= 0 && !sum->interrupted && sum->retried > 0) {
        nf__sweep_recorded again = {0};
        int64_t ign = 0, re = 0;
        rc = nf__sweep_load_records(p->sw, p->jsonl, p->csv, &again, &ign, &re);
        free(again.ids);
    }
    if (p->fd_lock >= 0) close(p->fd_lock); /* releases the lock */
    free(p->rec.ids);
    free(p->queue);
    free(p->w);
    return rc;
}

int nf_sweep_run(const nf_sweep *sw, const nf_sweep_options *opt, nf_sweep_summary *sum) {
    double t0 = nf_clock();
    memset(sum, 0, sizeof *sum);
    if (opt->jobs < 1)
        return nf_error(NF_EINVAL, "sweep: jobs = %d (expected >= 1)", opt->jobs);
    /* a relative DIR beginning with '-' would reach the workers as an option
     * (of netfrac or of PETSc): every path below starts "./-..." instead */
    char safe_out[NF_PATH_MAX];
    nf_sweep_options safe_opt = *opt;
    if (opt->out_dir[0] == '-') {
        if (snprintf(safe_out, sizeof safe_out, "./%s", opt->out_dir) >=
            (int)sizeof safe_out)
            return nf_error(NF_EIO, "output path '%s' too long", opt->out_dir);
        safe_opt.out_dir = safe_out;
        opt = &safe_opt;
    }
    pool p = {.sw = sw, .opt = opt, .fd_lock = -1, .fd_jsonl = -1, .fd_csv = -1};
    NF_TRY(take_folder(&p));
    int rc = open_records(&p, sum);
    if (rc >= 0) rc = make_queue(&p, sum);
    if (rc >= 0) {
        catch_stop(&p);
        rc = run_queue(&p, sum, t0);
    }
    rc = close_pool(&p, sum, rc);
    sum->wall_time_s = nf_clock() - t0;
    return rc;
}

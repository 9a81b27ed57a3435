/* outset.c - output sets: the files of one command in an output folder,
 * replaced as a whole (io.h).
 *
 * Method. An output folder (--out DIR) holds one command's files at a time,
 * listed in its manifest DIR/.netfrac. A command claims the folder first: a
 * missing or empty folder is taken (an empty manifest is written), one with
 * a manifest is netfrac's, anything else is refused. The new files are
 * written in full into a private folder DIR/.netfrac-new-XXXXXX, each flushed
 * to disk; then the swap: the manifest lists old and new files (state
 * replacing), the old set goes (its main file, results.json, first), the new
 * files are renamed in (the main file last), and the manifest lists the new
 * set (state complete). A reader that sees results.json sees only its own
 * run's files beside it. Files and the folder are fsync'd at each step.
 *
 * Every file is written through atomic_file.h, whose failure injection
 * (nf__io_fail_at, tests only) also counts this file's other fallible
 * steps: the staging folder, the manifest, the swap.
 */
#include "netfrac/io.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "base/fault.h"
#include "netfrac/atomic_file.h"
#include "netfrac/status.h"

/* ---- output sets (io.h) -------------------------------------------------------- */

#define SET_NAME_MAX 256

typedef struct manifest {
    char command[32];
    char state[16];          /* empty, replacing, complete */
    char main[SET_NAME_MAX]; /* "" if none */
    int n;
    char file[NF_IO_SET_MAX][SET_NAME_MAX]; /* size n */
} manifest;

/* 1 if name is a plain file name that a set may hold (no path, not hidden). */
static int set_name_ok(const char *name) {
    size_t len = strlen(name);
    if (len == 0 || len >= SET_NAME_MAX || name[0] == '.') return 0;
    for (const char *p = name; *p; p++)
        if (*p == '/' || (unsigned char)*p < 0x20 || *p == 0x7f) return 0;
    return 1;
}

static int in_list(const manifest *m, const char *name) {
    for (int i = 0; i < m->n; i++)
        if (!strcmp(m->file[i], name)) return 1;
    return 0;
}

static int add_file(manifest *m, const char *name, const char *where) {
    if (in_list(m, name)) return NF_OK;
    if (m->n >= NF_IO_SET_MAX)
        return nf_error(NF_EINTERNAL, "'%s': more than %d files in one output set", where,
                        NF_IO_SET_MAX);
    snprintf(m->file[m->n++], SET_NAME_MAX, "%s", name);
    return NF_OK;
}

static int join_path(char *buf, const char *dir, const char *name) {
    if (snprintf(buf, NF_PATH_MAX, "%s/%s", dir, name) >= NF_PATH_MAX)
        return nf_error(NF_EIO, "output path '%s/%s' too long", dir, name);
    return NF_OK;
}

static int sync_dir(const char *dir) {
    char probe[NF_PATH_MAX];
    NF_TRY(join_path(probe, dir, "x"));
    return nf_sync_parent(probe);
}

static int not_manifest(const char *dir, const char *path, int line) {
    return nf_error(NF_EINVAL,
                    "--out '%s': '%s' is not a netfrac manifest (line %d); remove it or "
                    "choose another --out",
                    dir, path, line);
}

/* Read DIR/.netfrac into *m; *exists = 0 (and m empty) when there is none. */
static int read_manifest(const char *dir, manifest *m, int *exists) {
    char path[NF_PATH_MAX], line[SET_NAME_MAX + 16];
    struct stat st;
    memset(m, 0, sizeof *m);
    *exists = 0;
    NF_TRY(join_path(path, dir, NF_IO_MANIFEST));
    if (lstat(path, &st) != 0) {
        if (errno == ENOENT) return NF_OK;
        return nf_error(NF_EIO, "cannot stat '%s': %s", path, strerror(errno));
    }
    if (!S_ISREG(st.st_mode) || st.st_size > 65536)
        return nf_error(NF_EINVAL,
                        "--out '%s': '%s' is not a netfrac manifest (not a regular file "
                        "of at most 64 KiB); remove it or choose another --out",
                        dir, path);
    int fd = open(path, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
    FILE *fp = fd >= 0 ? fdopen(fd, "r") : NULL;
    if (!fp) {
        int e = errno;
        if (fd >= 0) close(fd);
        return nf_error(NF_EIO, "cannot read '%s': %s", path, strerror(e));
    }
    int rc = NF_OK, n = 0;
    while (rc == NF_OK && fgets(line, sizeof line, fp)) {
        size_t len = strlen(line);
        n++;
        if (len == 0 || line[len - 1] != '\n') {
            rc = not_manifest(dir, path, n);
            break;
        }
        line[len - 1] = '\0';
        if (n == 1) {
            if (strcmp(line, NF_IO_MANIFEST_HEADER)) rc = not_manifest(dir, path, n);
            continue;
        }
        if (line[0] == '#' || !line[0]) continue;
        char *val = strchr(line, ' ');
        if (!val) {
            rc = not_manifest(dir, path, n);
            break;
        }
        *val++ = '\0';
        if (!strcmp(line, "command") && strlen(val) < sizeof m->command)
            snprintf(m->command, sizeof m->command, "%s", val);
        else if (!strcmp(line, "state") && strlen(val) < sizeof m->state)
            snprintf(m->state, sizeof m->state, "%s", val);
        else if (!strcmp(line, "main") && set_name_ok(val))
            snprintf(m->main, sizeof m->main, "%s", val);
        else if (!strcmp(line, "file") && set_name_ok(val))
            rc = add_file(m, val, path);
        else
            rc = not_manifest(dir, path, n);
    }
    if (rc == NF_OK && ferror(fp)) rc = nf_error(NF_EIO, "cannot read '%s'", path);
    if (rc == NF_OK && n == 0) rc = not_manifest(dir, path, 1);
    fclose(fp);
    if (rc == NF_OK) *exists = 1;
    return rc;
}

/* Replace DIR/.netfrac by m (a temporary, flushed, renamed, the folder flushed). */
static int write_manifest(const char *dir, const manifest *m) {
    nf_atomic_file f;
    FILE *fp;
    NF_TRY(nf_atomic_open(dir, NF_IO_MANIFEST, &f, &fp));
    fprintf(fp,
            "%s\n# the files of the last netfrac command run in this folder; netfrac "
            "replaces them as a set\n"
            "command %s\nstate %s\n",
            NF_IO_MANIFEST_HEADER, m->command, m->state);
    if (m->main[0]) fprintf(fp, "main %s\n", m->main);
    for (int i = 0; i < m->n; i++)
        fprintf(fp, "file %s\n", m->file[i]);
    int rc = nf_atomic_close(&f, fp);
    if (rc >= 0) rc = nf_atomic_commit(&f);
    if (f.tmp[0]) unlink(f.tmp);
    return rc;
}

/* Remove path; one that is already gone is fine. */
static int unlink_checked(const char *path) {
    if ((nf__io_injected_failure() || unlink(path) != 0) && errno != ENOENT)
        return nf_error(NF_EIO, "cannot remove '%s': %s", path, strerror(errno));
    return NF_OK;
}

/* Remove a staging folder and the files in it. */
static int remove_stage(const char *stage) {
    char p[NF_PATH_MAX];
    int rc = NF_OK;
    DIR *d = opendir(stage);
    if (d) {
        struct dirent *e;
        while ((e = readdir(d))) {
            if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
            if (join_path(p, stage, e->d_name) == NF_OK && unlink(p) != 0 &&
                errno != ENOENT && rc == NF_OK)
                rc = nf_error(NF_EIO, "cannot remove '%s': %s", p, strerror(errno));
        }
        closedir(d);
    }
    if (rmdir(stage) != 0 && errno != ENOENT && rc == NF_OK)
        rc = nf_error(NF_EIO, "cannot remove '%s': %s", stage, strerror(errno));
    return rc;
}

/* The name of d's next entry other than ".", ".." and netfrac's staging
 * folders, or NULL at the end. */
static const char *next_entry(DIR *d) {
    struct dirent *e;
    while ((e = readdir(d)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..") &&
            strncmp(e->d_name, NF_IO_STAGE_PREFIX, strlen(NF_IO_STAGE_PREFIX)))
            return e->d_name;
    return NULL;
}

/* The first entry of dir other than ".", "..", staging folders and skip
 * (NULL: none) to *name; 0 if there is none. */
static int first_entry(const char *dir, const char *skip, char *name, size_t size) {
    DIR *d = opendir(dir);
    int found = 0;
    if (!d) return 0;
    const char *e;
    while (!found && (e = next_entry(d))) {
        if (skip && !strcmp(e, skip)) continue;
        snprintf(name, size, "%s", e);
        found = 1;
    }
    closedir(d);
    return found;
}

/* A folder that an earlier netfrac (before output sets) wrote: no manifest,
 * only regular files, every one of a name netfrac writes (LEGACY_NAMES, or a
 * figure or VTK file), among them results.json, case.ini or checkpoint.bin.
 * Its files but checkpoint.bin are listed in *m as the previous set (so the
 * new set replaces them); 1 if it is one, 0 if not (then bad names an entry that is not
 * netfrac's, if there is one). */
static const char *const LEGACY_NAMES[] = {
    "results.json", "case.ini",      "notched.csv",  "unnotched.csv", "checkpoint.bin",
    "critical.vtu", "decay.csv",     "fit.csv",      "fit.json",      "identify.csv",
    "identify.json", "network.data", "in.minimize",  "strand.table",  "predict.json"};
static int legacy_folder(const char *dir, manifest *m, char *bad, size_t bad_size) {
    DIR *d = opendir(dir);
    if (!d) return 0;
    int ok = 1, signature = 0;
    const char *name;
    memset(m, 0, sizeof *m);
    while (ok && (name = next_entry(d))) {
        char p[NF_PATH_MAX];
        struct stat st;
        if (!set_name_ok(name) || join_path(p, dir, name) < 0 || lstat(p, &st) != 0 ||
            !S_ISREG(st.st_mode)) {
            snprintf(bad, bad_size, "%s", name);
            ok = 0;
            break;
        }
        int known = 0;
        for (size_t i = 0; i < sizeof LEGACY_NAMES / sizeof *LEGACY_NAMES; i++)
            if (!strcmp(name, LEGACY_NAMES[i])) known = 1;
        size_t len = strlen(name);
        const char *ext = len > 4 ? name + len - 4 : "";
        if (!strcmp(ext, ".png") || !strcmp(ext, ".svg") || !strcmp(ext, ".vtu") ||
            !strcmp(ext, ".pvd"))
            known = 1;
        if (!known || m->n >= NF_IO_SET_MAX) {
            snprintf(bad, bad_size, "%s", name);
            ok = 0;
            break;
        }
        if (!strcmp(name, "results.json") || !strcmp(name, "case.ini") ||
            !strcmp(name, "checkpoint.bin"))
            signature = 1;
        if (strcmp(name, "checkpoint.bin")) /* not a set's file: the run keeps it */
            snprintf(m->file[m->n++], SET_NAME_MAX, "%s", name);
        if (!strcmp(name, "results.json")) /* removed first, renamed in last */
            snprintf(m->main, sizeof m->main, "results.json");
    }
    closedir(d);
    if (!(ok && signature)) memset(m, 0, sizeof *m);
    return ok && signature;
}

/* A sweep folder that an earlier netfrac (before output sets) wrote: no
 * manifest, a regular results.jsonl, and nothing but results.jsonl,
 * results.csv, .sweep.lock and the folder cases. 1 if it is one (else bad
 * names an entry that is not the sweep's). */
static int legacy_sweep_folder(const char *dir, char *bad, size_t bad_size) {
    DIR *d = opendir(dir);
    if (!d) return 0;
    int ok = 1, jsonl = 0;
    const char *name;
    while (ok && (name = next_entry(d))) {
        char p[NF_PATH_MAX];
        struct stat st;
        if (join_path(p, dir, name) < 0 || lstat(p, &st) != 0) {
            ok = 0;
        } else if (!strcmp(name, "cases")) {
            ok = S_ISDIR(st.st_mode);
        } else if (!strcmp(name, "results.jsonl")) {
            ok = S_ISREG(st.st_mode), jsonl = 1;
        } else {
            ok = S_ISREG(st.st_mode) &&
                 (!strcmp(name, "results.csv") || !strcmp(name, ".sweep.lock"));
        }
        if (!ok) snprintf(bad, bad_size, "%s", name);
    }
    closedir(d);
    return ok && jsonl;
}

int nf_io_set_claim(nf_io_set *set, const char *dir, const char *command) {
    struct stat st;
    char other[SET_NAME_MAX];
    int exists = 0, rc;
    memset(set, 0, sizeof *set);
    if (strlen(dir) >= sizeof set->dir)
        return nf_error(NF_EINVAL, "--out '%s': path too long", dir);
    if (strlen(command) >= sizeof set->command)
        return nf_error(NF_EINTERNAL, "output set: command name '%s' too long", command);
    manifest *m = malloc(sizeof *m);
    if (!m) return nf_error(NF_ENOMEM, "claiming '%s': out of memory", dir);
    if (stat(dir, &st) != 0) {
        if (errno != ENOENT) {
            rc = nf_error(NF_EIO, "output directory '%s': %s", dir, strerror(errno));
            goto done;
        }
        if ((rc = nf_io_mkdir_p(dir)) < 0) goto done;
        set->made_dir = 1;
    } else if (!S_ISDIR(st.st_mode)) {
        rc = nf_error(NF_EIO, "output directory '%s' exists and is not a directory", dir);
        goto done;
    }
    if ((rc = read_manifest(dir, m, &exists)) < 0) goto done;
    const int nonempty = !exists && !set->made_dir && first_entry(dir, NULL, other, sizeof other);
    if (nonempty && !strcmp(command, "sweep") && legacy_sweep_folder(dir, other, sizeof other)) {
        /* an earlier netfrac's sweep: its records are read and resumed */
        memset(m, 0, sizeof *m);
        snprintf(m->command, sizeof m->command, "sweep");
        snprintf(m->state, sizeof m->state, "empty");
        if ((rc = write_manifest(dir, m)) < 0) goto done;
        exists = 1;
    } else if (nonempty && strcmp(command, "sweep") &&
               legacy_folder(dir, m, other, sizeof other)) {
        /* an earlier netfrac's folder: its files become the previous set */
        snprintf(m->command, sizeof m->command, "%s", command);
        snprintf(m->state, sizeof m->state, "complete");
        if ((rc = write_manifest(dir, m)) < 0) goto done;
        exists = 1;
    }
    if (!exists && nonempty) {
        rc = nf_error(NF_EINVAL,
                      "--out '%s': the folder holds files that netfrac did not write "
                      "(e.g. '%s'); netfrac writes only into an empty folder or one "
                      "that it wrote before (with a %s manifest): empty it or "
                      "choose another --out",
                      dir, other, NF_IO_MANIFEST);
        goto done;
    }
    if (exists) {
        /* a sweep's folder holds a sweep, and a sweep only its own folder */
        int was = !strcmp(m->command, "sweep"), is = !strcmp(command, "sweep");
        if (was != is) {
            rc = nf_error(NF_EINVAL,
                          "--out '%s' holds the files of netfrac %s; netfrac %s does not "
                          "write beside them: choose another --out",
                          dir, m->command[0] ? m->command : "(unknown)", command);
            goto done;
        }
    }
    /* staging folders of a command that was killed go */
    char p[NF_PATH_MAX];
    DIR *d = set->made_dir ? NULL : opendir(dir);
    struct dirent *e;
    while (d && (e = readdir(d)))
        if (!strncmp(e->d_name, NF_IO_STAGE_PREFIX, strlen(NF_IO_STAGE_PREFIX)) &&
            join_path(p, dir, e->d_name) == NF_OK)
            remove_stage(p);
    if (d) closedir(d);
    if (!exists) {
        memset(m, 0, sizeof *m);
        snprintf(m->command, sizeof m->command, "%s", command);
        snprintf(m->state, sizeof m->state, "empty");
        if ((rc = write_manifest(dir, m)) < 0) goto done;
    }
    snprintf(set->dir, sizeof set->dir, "%s", dir);
    snprintf(set->command, sizeof set->command, "%s", command);
    rc = NF_OK;
done:
    if (rc < 0 && set->made_dir) rmdir(dir);
    if (rc < 0) set->made_dir = 0;
    free(m);
    return rc;
}

int nf_io_set_stage(nf_io_set *set) {
    if (snprintf(set->stage, sizeof set->stage, "%s/%sXXXXXX", set->dir,
                 NF_IO_STAGE_PREFIX) >= (int)sizeof set->stage) {
        set->stage[0] = '\0';
        return nf_error(NF_EIO, "output path '%s' too long", set->dir);
    }
    if (nf__io_injected_failure() || !mkdtemp(set->stage)) {
        int e = errno;
        set->stage[0] = '\0';
        return nf_error(NF_EIO, "cannot create a folder in '%s': %s", set->dir,
                        strerror(e));
    }
    return NF_OK;
}

void nf_io_set_discard(nf_io_set *set) {
    if (set->stage[0]) remove_stage(set->stage);
    set->stage[0] = '\0';
}

/* The staged files, each flushed to disk, into *m. */
static int list_stage(const nf_io_set *set, manifest *m) {
    char p[NF_PATH_MAX];
    struct stat st;
    int rc = NF_OK;
    DIR *d = opendir(set->stage);
    if (!d) return nf_error(NF_EIO, "cannot read '%s': %s", set->stage, strerror(errno));
    struct dirent *e;
    while (rc == NF_OK && (e = readdir(d))) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        if ((rc = join_path(p, set->stage, e->d_name)) < 0) break;
        if (!set_name_ok(e->d_name) || lstat(p, &st) != 0 || !S_ISREG(st.st_mode)) {
            rc = nf_error(NF_EINTERNAL, "output set: '%s' is not a plain result file", p);
            break;
        }
        if ((rc = add_file(m, e->d_name, set->dir)) < 0) break;
        int fd = open(p, O_RDONLY | O_CLOEXEC);
        if (fd < 0 || nf__io_injected_failure() || fsync(fd) != 0)
            rc = nf_error(NF_EIO, "cannot write '%s': %s", p, strerror(errno));
        if (fd >= 0) close(fd);
    }
    closedir(d);
    if (rc == NF_OK) rc = sync_dir(set->stage);
    return rc;
}

int nf_io_set_commit(nf_io_set *set, const char *main_file) {
    char from[NF_PATH_MAX], to[NF_PATH_MAX];
    int exists, rc, swapping = 0;
    manifest *old = malloc(sizeof *old), *nw = calloc(1, sizeof *nw),
             *all = malloc(sizeof *all);
    if (!old || !nw || !all) {
        rc = nf_error(NF_ENOMEM, "writing '%s': out of memory", set->dir);
        goto done;
    }
    if ((rc = list_stage(set, nw)) < 0) goto done;
    if (main_file && !in_list(nw, main_file)) {
        rc = nf_error(NF_EINTERNAL, "output set: no %s in '%s'", main_file, set->stage);
        goto done;
    }
    snprintf(nw->command, sizeof nw->command, "%s", set->command);
    snprintf(nw->main, sizeof nw->main, "%s", main_file ? main_file : "");
    if ((rc = read_manifest(set->dir, old, &exists)) < 0) goto done;
    /* the manifest lists both sets while they are swapped (killed then, the
       next command in this folder removes both) */
    *all = *nw;
    snprintf(all->state, sizeof all->state, "replacing");
    for (int i = 0; i < old->n && rc >= 0; i++)
        rc = add_file(all, old->file[i], set->dir);
    if (rc < 0 || (rc = write_manifest(set->dir, all)) < 0) goto done;
    swapping = 1;
    /* the old set goes, its main file first; then the new one comes, its
       main file last: results.json is never beside another run's files */
    if (old->main[0]) {
        if ((rc = join_path(to, set->dir, old->main)) < 0 || (rc = unlink_checked(to)) < 0)
            goto done;
    }
    for (int i = 0; i < old->n; i++) {
        if (in_list(nw, old->file[i])) continue; /* replaced by the rename */
        if ((rc = join_path(to, set->dir, old->file[i])) < 0 ||
            (rc = unlink_checked(to)) < 0)
            goto done;
    }
    for (int pass = 0; pass < 2; pass++)
        for (int i = 0; i < nw->n; i++) {
            if ((pass == 1) != (main_file && !strcmp(nw->file[i], main_file))) continue;
            if ((rc = join_path(from, set->stage, nw->file[i])) < 0 ||
                (rc = join_path(to, set->dir, nw->file[i])) < 0)
                goto done;
            if (nf__io_injected_failure() || rename(from, to) != 0) {
                rc = nf_error(NF_EIO, "cannot rename '%s' to '%s': %s", from, to,
                              strerror(errno));
                goto done;
            }
        }
    if ((rc = sync_dir(set->dir)) < 0) goto done;
    snprintf(nw->state, sizeof nw->state, "complete");
    if ((rc = write_manifest(set->dir, nw)) < 0) goto done;
    swapping = 0;
done:
    if (rc < 0 && swapping) {
        /* a swap that failed half-way leaves neither set */
        for (int i = 0; i < all->n; i++)
            if (join_path(to, set->dir, all->file[i]) == NF_OK) unlink(to);
        all->n = 0, all->main[0] = '\0';
        snprintf(all->state, sizeof all->state, "empty");
        write_manifest(set->dir, all);
    }
    nf_io_set_discard(set);
    free(old), free(nw), free(all);
    return rc;
}

int nf_io_set_end(nf_io_set *set, int keep) {
    char p[NF_PATH_MAX], other[SET_NAME_MAX];
    int exists, rc = NF_OK;
    if (!set->dir[0]) return NF_OK;
    nf_io_set_discard(set);
    manifest *m = malloc(sizeof *m);
    if (!m) return nf_error(NF_ENOMEM, "'%s': out of memory", set->dir);
    if ((rc = read_manifest(set->dir, m, &exists)) < 0 || !exists) goto done;
    if (!keep && m->n > 0) { /* the previous set goes, its main file first */
        if (m->main[0] && (rc = join_path(p, set->dir, m->main)) == NF_OK)
            rc = unlink_checked(p);
        for (int i = 0; i < m->n && rc >= 0; i++)
            if ((rc = join_path(p, set->dir, m->file[i])) == NF_OK) rc = unlink_checked(p);
        if (rc < 0) goto done;
        m->n = 0, m->main[0] = '\0';
        snprintf(m->command, sizeof m->command, "%s", set->command);
        snprintf(m->state, sizeof m->state, "empty");
        if ((rc = write_manifest(set->dir, m)) < 0) goto done;
    }
    /* a manifest of no files, alone in its folder, goes (and the folder if
       this set made it): a command that wrote nothing leaves nothing */
    if (m->n == 0 && !first_entry(set->dir, NF_IO_MANIFEST, other, sizeof other)) {
        if ((rc = join_path(p, set->dir, NF_IO_MANIFEST)) == NF_OK &&
            unlink(p) != 0 && errno != ENOENT)
            rc = nf_error(NF_EIO, "cannot remove '%s': %s", p, strerror(errno));
        if (rc == NF_OK && set->made_dir) rmdir(set->dir);
    }
done:
    free(m);
    set->dir[0] = '\0';
    return rc;
}

int nf_io_write_set(const char *dir, const char *command, const char *main_file,
                    int (*write)(const char *stage, void *ctx), void *ctx) {
    nf_io_set set;
    int rc = nf_io_set_claim(&set, dir, command);
    if (rc >= 0) rc = nf_io_set_stage(&set);
    if (rc >= 0) rc = write(set.stage, ctx);
    if (rc >= 0) rc = nf_io_set_commit(&set, main_file);
    int rc2 = nf_io_set_end(&set, 1);
    return rc < 0 ? rc : rc2;
}

int nf_io_set_adopt(const char *dir, const char *command) {
    manifest *m = calloc(1, sizeof *m);
    if (!m) return nf_error(NF_ENOMEM, "'%s': out of memory", dir);
    snprintf(m->command, sizeof m->command, "%s", command);
    snprintf(m->state, sizeof m->state, "empty");
    int rc = write_manifest(dir, m);
    free(m);
    return rc;
}

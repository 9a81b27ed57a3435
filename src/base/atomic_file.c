/* atomic_file.c - files written whole or not at all (atomic_file.h). */
#include "netfrac/atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "base/fault.h"
#include "netfrac/status.h"

int nf__io_fail_at = 0;

int nf__io_injected_failure(void) {
    if (nf__io_fail_at > 0 && --nf__io_fail_at == 0) {
        errno = EIO;
        return 1;
    }
    return 0;
}


int nf_atomic_open(const char *dir, const char *name, nf_atomic_file *f, FILE **fp) {
    *fp = NULL;
    f->renamed = 0;
    f->tmp[0] = '\0';
    if (snprintf(f->final, sizeof f->final, "%s/%s", dir, name) >= (int)sizeof f->final)
        return nf_error(NF_EIO, "output path '%s/%s' too long", dir, name);
    snprintf(f->tmp, sizeof f->tmp, "%s/.%s.XXXXXX", dir, name);
    int fd = nf__io_injected_failure() ? -1 : mkstemp(f->tmp);
    if (fd < 0) {
        int e = errno;
        f->tmp[0] = '\0';
        return nf_error(NF_EIO, "cannot create '%s' (temporary in '%s'): %s", f->final,
                        dir, strerror(e));
    }
    fchmod(fd, 0644); /* mkstemp makes 0600; results are for reading */
    *fp = fdopen(fd, "w");
    if (!*fp) {
        int e = errno;
        close(fd);
        return nf_error(NF_EIO, "cannot write '%s': %s", f->final, strerror(e));
    }
    return NF_OK;
}

int nf_atomic_close(nf_atomic_file *f, FILE *fp) {
    int bad = ferror(fp) || fflush(fp) != 0;
    int e = errno;
    if (!bad && fsync(fileno(fp)) != 0) bad = 1, e = errno; /* whole after a crash */
    if (fclose(fp) != 0) {
        bad = 1;
        e = errno;
    }
    if (!bad && nf__io_injected_failure()) {
        bad = 1;
        e = errno;
    }
    if (bad) return nf_error(NF_EIO, "cannot write '%s': %s", f->final, strerror(e));
    return NF_OK;
}

int nf_sync_parent(const char *path) {
    char d[NF_PATH_MAX];
    snprintf(d, sizeof d, "%s", path);
    char *slash = strrchr(d, '/');
    if (slash == d) slash[1] = '\0';
    else if (slash) *slash = '\0';
    else snprintf(d, sizeof d, ".");
    int fd = open(d, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0 || fsync(fd) != 0) {
        int e = errno;
        if (fd >= 0) close(fd);
        if (e == EINVAL || e == EROFS) return NF_OK; /* a folder that cannot be synced */
        return nf_error(NF_EIO, "cannot flush the folder '%s': %s", d, strerror(e));
    }
    close(fd);
    return NF_OK;
}

int nf_atomic_commit(nf_atomic_file *f) {
    if (nf__io_injected_failure() || rename(f->tmp, f->final) != 0)
        return nf_error(NF_EIO, "cannot rename '%s' to '%s': %s", f->tmp, f->final,
                        strerror(errno));
    f->tmp[0] = '\0';
    f->renamed = 1;
    return nf_sync_parent(f->final);
}

void nf_atomic_discard(nf_atomic_file *f) {
    if (f->tmp[0]) unlink(f->tmp);
    if (f->renamed) unlink(f->final);
    f->tmp[0] = '\0';
    f->renamed = 0;
}

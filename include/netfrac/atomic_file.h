/* atomic_file.h - one file written whole or not at all: created as
 * DIR/.NAME.XXXXXX, flushed and fsync'd when closed, renamed to DIR/NAME
 * and the folder fsync'd when committed. A reader (or a crash) sees either
 * the old DIR/NAME or the complete new one.
 *
 * Its failure injection for tests: base/fault.h. */
#ifndef NETFRAC_ATOMIC_FILE_H
#define NETFRAC_ATOMIC_FILE_H

#include <stdio.h>

#include "netfrac/path.h"

typedef struct nf_atomic_file {
    char tmp[NF_PATH_MAX];   /* "" once removed or renamed */
    char final[NF_PATH_MAX]; /* DIR/NAME */
    int renamed;             /* 1 after a successful commit */
} nf_atomic_file;

/* Create DIR/.NAME.XXXXXX (mode 0644) and open it for writing in *fp. */
int nf_atomic_open(const char *dir, const char *name, nf_atomic_file *f, FILE **fp);
/* Flush, fsync and close fp; NF_EIO on any write error. */
int nf_atomic_close(nf_atomic_file *f, FILE *fp);
/* Rename the temporary to DIR/NAME and fsync the folder. A file made by
 * another writer under a temporary name can be committed the same way by
 * filling tmp and final and leaving renamed = 0. */
int nf_atomic_commit(nf_atomic_file *f);
/* Remove whatever exists of it: the temporary, or the final file if this
 * nf_atomic_file renamed it (to undo a set of files when a later one fails). */
void nf_atomic_discard(nf_atomic_file *f);

/* fsync the folder that holds path (its renames and removals persist); a
 * folder that cannot be synced (EINVAL, EROFS) is fine. */
int nf_sync_parent(const char *path);

#endif

/* status.h - status codes and the error record shared by every module.
 *
 * Conventions (written once, used everywhere):
 *  - Fallible functions return int: NF_OK (0) on success, a negative nf_status
 *    on error. They record a message with nf_error() before returning, so the
 *    caller (in the end only the CLI) can print one clear line.
 *  - Numerical outcomes (non-convergence, rupture, indefinite Hessian) are NOT
 *    errors; they travel in reason enums of the modules that produce them.
 *  - The error record is thread-local: worker threads do not clobber it.
 */
#ifndef NETFRAC_STATUS_H
#define NETFRAC_STATUS_H

#include <stdarg.h>

typedef enum nf_status {
    NF_OK = 0,
    NF_EINVAL = -1,   /* invalid input: key, value, file content */
    NF_ENOMEM = -2,   /* out of memory */
    NF_EIO = -3,      /* file could not be read or written */
    NF_ESOLVER = -4,  /* solver failure that the protocol could not recover */
    NF_EINTERNAL = -5 /* broken invariant: a bug */
} nf_status;

/* Record status code, location and a printf-style message; returns code. */
int nf__error(int code, const char *file, int line, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
#define nf_error(code, ...) nf__error((code), __FILE__, __LINE__, __VA_ARGS__)

/* The last recorded message of this thread ("" if none). */
const char *nf_error_message(void);
/* "file:line" of the last recorded error of this thread. */
const char *nf_error_where(void);
/* Forget the recorded error. */
void nf_error_clear(void);
/* Name of a status code ("invalid input", ...). */
const char *nf_status_name(int code);

/* Propagate a failing status unchanged. */
#define NF_TRY(expr)                                                                     \
    do {                                                                                 \
        int nf__rc = (expr);                                                             \
        if (nf__rc < 0) return nf__rc;                                                   \
    } while (0)

#endif

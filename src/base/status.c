/* status.c - the thread-local error record (status.h). */
#include "netfrac/status.h"

#include <stdio.h>

static _Thread_local char err_msg[1024];
static _Thread_local char err_where[256];

int nf__error(int code, const char *file, int line, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err_msg, sizeof err_msg, fmt, ap);
    va_end(ap);
    snprintf(err_where, sizeof err_where, "%s:%d", file, line);
    return code;
}

const char *nf_error_message(void) {
    return err_msg;
}

const char *nf_error_where(void) {
    return err_where;
}

void nf_error_clear(void) {
    err_msg[0] = '\0';
    err_where[0] = '\0';
}

const char *nf_status_name(int code) {
    switch (code) {
    case NF_OK: return "ok";
    case NF_EINVAL: return "invalid input";
    case NF_ENOMEM: return "out of memory";
    case NF_EIO: return "input/output error";
    case NF_ESOLVER: return "solver failure";
    case NF_EINTERNAL: return "internal error";
    default: return "unknown status";
    }
}

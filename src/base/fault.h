/* fault.h - failure injection for tests (private to src/ and its tests).
 *
 * nf__io_fail_at: when > 0, the k-th fallible file step (create, close,
 * rename in atomic_file.c, and outset.c's staging folder, manifest and swap,
 * which count with the same counter) fails with EIO as if the disk did, so
 * tests can drive every cleanup path. nf__io_injected_failure() counts one
 * fallible step: 1 (errno = EIO) when it is the one to fail. */
#ifndef NETFRAC_BASE_FAULT_H
#define NETFRAC_BASE_FAULT_H

extern int nf__io_fail_at;
int nf__io_injected_failure(void);

#endif

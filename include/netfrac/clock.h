/* clock.h - wall time for the solver statistics, progress lines and
 * checkpoints. */
#ifndef NETFRAC_CLOCK_H
#define NETFRAC_CLOCK_H

/* Seconds on a monotonic clock (CLOCK_MONOTONIC). */
double nf_clock(void);

#endif

/* clock.c - the monotonic clock (clock.h). */
#include "netfrac/clock.h"

#include <time.h>

double nf_clock(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

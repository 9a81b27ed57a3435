/* fuzz_sweep.c - libFuzzer target: a sweep file, then its first cases expanded
 * into case files (the worker's input). */
#include <stdio.h>

#include "fuzz_input.h"
#include "netfrac/status.h"
#include "netfrac/sweep.h"

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size) {
    char path[64];
    int fd = fuzz_file(data, size, path, sizeof path);
    if (fd < 0) return 0;
    nf_sweep *sw = NULL;
    if (nf_sweep_read(path, &sw) == NF_OK) {
        FILE *sink = fopen("/dev/null", "w");
        for (int64_t i = 0; sink && i < 4 && i < sw->n_cases; i++)
            if (nf_sweep_case_ini(sw, i, sink) < 0) break;
        if (sink) fclose(sink);
        nf_sweep_destroy(&sw);
    }
    close(fd);
    nf_error_clear();
    return 0;
}

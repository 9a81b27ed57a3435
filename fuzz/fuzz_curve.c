/* fuzz_curve.c - libFuzzer target: a measured pure-shear curve (h,force CSV) as
 * `identify` reads it, in millimetres and newtons. */
#include "fuzz_input.h"
#include "netfrac/measured.h"
#include "netfrac/status.h"

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size) {
    char path[64];
    int fd = fuzz_file(data, size, path, sizeof path);
    if (fd < 0) return 0;
    nf_measured m = {0};
    if (nf_measured_read(path, "curve", "h,force", 1e-3, 1.0, 4, &m) == NF_OK)
        nf_measured_free(&m);
    close(fd);
    nf_error_clear();
    return 0;
}

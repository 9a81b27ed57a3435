/* fuzz_table.c - libFuzzer target: a measured strand table (length,force CSV)
 * read as strand.table and turned into a tabulated law, which is then evaluated. */
#include "fuzz_input.h"
#include "netfrac/measured.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size) {
    char path[64];
    int fd = fuzz_file(data, size, path, sizeof path);
    if (fd < 0) return 0;
    nf_measured m = {0};
    if (nf_measured_read(path, "strand.table", "length,force", 1.0, 1.0, 2, &m) == NF_OK)
        nf_measured_free(&m);
    nf_strand_params sp;
    nf_strand_params_init(&sp);
    sp.law = NF_LAW_TABLE;
    sp.table = path;
    nf_strand *law = NULL;
    if (nf_strand_create(&sp, &law) == NF_OK) {
        nf_strand_info info;
        nf_strand_get_info(law, &info);
        for (int k = 0; k <= 16; k++) {
            double f, df, u;
            nf_strand_eval(law, info.L0 + (info.L_f - info.L0) * k / 16.0, &f, &df, &u);
        }
        nf_strand_destroy(&law);
    }
    close(fd);
    nf_error_clear();
    return 0;
}

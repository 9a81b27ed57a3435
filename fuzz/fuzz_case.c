/* fuzz_case.c - libFuzzer target: a case file (INI), then each of its lines as a
 * --set override, then validation and the INI echo. Nothing may crash, hang or
 * read out of bounds; every refusal is a status, not an abort. */
#include <stdlib.h>
#include <string.h>

#include "fuzz_input.h"
#include "netfrac/config.h"
#include "netfrac/status.h"

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size) {
    char path[64];
    int fd = fuzz_file(data, size, path, sizeof path);
    if (fd < 0) return 0;
    nf_case c;
    nf_case_default(&c);
    if (nf_case_read_file(&c, path) == NF_OK && nf_case_validate(&c) == NF_OK) {
        FILE *sink = fopen("/dev/null", "w");
        if (sink) nf_case_write_ini(&c, sink), fclose(sink);
    }
    close(fd);
    /* the same bytes as --set lines */
    char *text = malloc(size + 1);
    if (!text) return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    nf_case_default(&c);
    for (char *line = strtok(text, "\n"); line; line = strtok(NULL, "\n"))
        nf_case_set(&c, line);
    nf_case_validate(&c);
    free(text);
    nf_error_clear();
    return 0;
}

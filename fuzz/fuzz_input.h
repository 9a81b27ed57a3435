/* fuzz_input.h - the fuzzer's bytes as a regular file the parsers can open
 * (a memfd, named /proc/self/fd/N), for the libFuzzer targets in this folder. */
#ifndef NETFRAC_FUZZ_INPUT_H
#define NETFRAC_FUZZ_INPUT_H

#define _GNU_SOURCE
#include <stdio.h>
#include <sys/mman.h>
#include <unistd.h>

/* Write data to a fresh memfd; path receives its name. Returns the fd or -1. */
static int fuzz_file(const unsigned char *data, size_t size, char *path, size_t n) {
    int fd = memfd_create("netfrac-fuzz", 0);
    if (fd < 0) return -1;
    size_t done = 0;
    while (done < size) {
        ssize_t w = write(fd, data + done, size - done);
        if (w <= 0) {
            close(fd);
            return -1;
        }
        done += (size_t)w;
    }
    snprintf(path, n, "/proc/self/fd/%d", fd);
    return fd;
}

#endif

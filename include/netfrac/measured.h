/* measured.h - a measured two-column curve read from a CSV file: a strand's
 * force-length curve (strand.table, fit-strand) or a pure-shear loading curve
 * (identify), with its units converted to the case's (methods.md §8).
 *
 * File format: one "x,y" pair of finite numbers per line; blank lines and
 * '#' comments ignored; the first non-comment line may be a header. Both
 * columns must increase strictly (a monotonic law or loading curve).
 * The file must be a regular file of at most NF_MEASURED_MAX_BYTES (64 MiB,
 * millions of rows; a device, pipe or directory is refused before anything is
 * read) and text: a NUL byte is refused with its line.
 * Failure: NF_EIO (cannot open/read) or NF_EINVAL with a message
 * "<key> = <path>: line <n>: <value> ...: <what is allowed>".
 */
#ifndef NETFRAC_MEASURED_H
#define NETFRAC_MEASURED_H

#include <stdint.h>

#define NF_MEASURED_MAX_BYTES (64LL << 20)

typedef struct nf_measured {
    int64_t n;     /* data rows */
    double *x;     /* size n: first column x unit [case unit] */
    double *y;     /* size n: second column x unit [case unit] */
    int64_t *line; /* size n: line of the file each row came from */
} nf_measured;

/* Read path into m (which must be zeroed or freed). key names the input in
 * messages ("strand.table", "curve"); cols names the columns ("length,force");
 * x_unit, y_unit (> 0) convert the file's units to the case's; n_min is the
 * fewest rows allowed. On error m is left empty. */
int nf_measured_read(const char *path, const char *key, const char *cols, double x_unit,
                     double y_unit, int64_t n_min, nf_measured *m);
void nf_measured_free(nf_measured *m);
/* Check without reading it that path can be opened and is a regular file of at
 * most NF_MEASURED_MAX_BYTES (what nf_measured_read checks first). */
int nf_measured_check_file(const char *path, const char *key);

#endif

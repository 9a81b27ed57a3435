/* config.h - the case: every input of a run, read from an INI case file
 * and --set overrides, validated, and echoed into results.json.
 *
 * The set of keys is one table (config.c); it drives parsing, validation,
 * defaults, the echo and `netfrac keys` documentation. Unknown sections or
 * keys, malformed numbers and out-of-range values are NF_EINVAL with a message
 * naming section.key, the value and what is allowed.
 */
#ifndef NETFRAC_CONFIG_H
#define NETFRAC_CONFIG_H

#include <stdint.h>
#include <stdio.h>

#include "netfrac/lattice.h"
#include "netfrac/solver.h"
#include "netfrac/strand.h"

#define NF_PATH_MAX 4096

typedef struct nf_case {
    char name[256];                /* [case] name: label for outputs */
    nf_strand_params strand;       /* [strand] */
    char table_path[NF_PATH_MAX];  /* strand.table, resolved against the case dir */
    nf_lattice_params lattice;     /* [network]; lattice.L0 is filled from the strand */
    nf_solver_params solver;       /* [solver] */
    int64_t write_curves;          /* [output] curves = true|false */
    int64_t write_vtk;             /* [output] vtk = true|false */
} nf_case;

/* Defaults: the built-in default case (runs in seconds). */
void nf_case_default(nf_case *c);

/* Read an INI case file into c (which holds defaults or earlier values).
 * Relative table paths are resolved against the file's directory. */
int nf_case_read_file(nf_case *c, const char *path);

/* Apply one override "section.key=value". */
int nf_case_set(nf_case *c, const char *assignment);

/* Cross-key checks after all values are in (e.g. stretch_f and L0 not both
 * given). Per-key range checks happen as values are read. */
int nf_case_validate(const nf_case *c);

/* Write every key with its current value as INI text (the echo). */
int nf_case_write_ini(const nf_case *c, FILE *fp);

/* Print the key table: section, key, default, unit, allowed, meaning. */
void nf_case_print_keys(FILE *fp);

/* Opaque cJSON object of every key (sections as objects); caller frees with
 * cJSON_Delete. Returns NULL on out of memory. */
void *nf_case_to_json(const nf_case *c);

#endif

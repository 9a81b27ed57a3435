/* config.h - the case: every input of a run, read from an INI case file
 * and --set overrides, validated, and echoed into results.json.
 *
 * The set of keys is one table (config_keys.c); it drives parsing, validation,
 * defaults, the echo and `netfrac keys` documentation. Unknown sections or
 * keys, malformed numbers and out-of-range values are NF_EINVAL with a message
 * naming section.key, the value and what is allowed.
 */
#ifndef NETFRAC_CONFIG_H
#define NETFRAC_CONFIG_H

#include <stdint.h>
#include <stdio.h>

#include "netfrac/case.h"
#include "netfrac/strand.h"


/* NF_EINVAL naming path:line if a line of the INI text is longer than inih
 * reads whole (it would split it silently); hint says what to do. */
int nf_ini_check_lines(const char *text, const char *path, const char *hint);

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

/* Write every key with its current value as INI text (the echo). A path
 * (strand.table) is written as the absolute canonical path of its file, so
 * the echo reruns from any directory. */
int nf_case_write_ini(const nf_case *c, FILE *fp);
/* The same with paths as stored (the sweep's case ids hash this text: ids
 * stay as they were, whatever the links on the way to a table). */
int nf_case_write_ini_stored(const nf_case *c, FILE *fp);

/* FNV-1a 64 of every key that can change a result, as
 * nf_case_write_ini_stored writes it (section.key = value lines; not
 * case.name, solver.threads, solver.checkpoint_every, [output]): a sweep's
 * case id, and the case a checkpoint belongs to. NF_ENOMEM. */
int nf_case_hash(const nf_case *c, uint64_t *out);

/* Print the key table: section, key, default, unit, allowed, meaning. */
void nf_case_print_keys(FILE *fp);

/* The strand parameters to pass to nf_strand_create, with defaults resolved:
 * a [strand] default is dropped (NAN) when it does not belong to the chosen
 * parametrisation. Giving K1, K2 or Lx drops the nonlinearity and Lx_over_Lf
 * defaults and L_f; giving L0 drops stretch_f; law = linear drops
 * nonlinearity and Lx_over_Lf; law = table drops nonlinearity, Lx_over_Lf,
 * L_f, stretch_f and f_f. Keys set explicitly are never dropped. A key counts
 * as set when c->given says so or when its value differs from the default
 * (so code that fills c->strand directly also works). out->table points into
 * c->table_path (NULL if none): c must outlive out. c->strand already holds
 * this resolution after nf_case_default/read_file/set. Always NF_OK. */
int nf_case_strand_params(const nf_case *c, nf_strand_params *out);

/* Was "section.key" set explicitly (case file or --set)? 0 also for unknown
 * keys. */
int nf_case_is_given(const nf_case *c, const char *section_key);

/* Names used in case files and outputs: "mfjc", "linear", "table";
 * "stress-free", "prestressed". "?" when out of range. */
const char *nf_case_law_name(int law);
const char *nf_case_reference_name(int reference);

/* Opaque cJSON object of every key (sections as objects); caller frees with
 * cJSON_Delete. Returns NULL on out of memory. */
void *nf_case_to_json(const nf_case *c);

#endif

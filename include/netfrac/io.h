/* io.h - result files and output sets. A command's files are written in full
 * into a private folder inside the output folder and swapped in as a set
 * (nf_io_set_*), so a failed run leaves no half-written results and a folder
 * never mixes two runs' files. */
#ifndef NETFRAC_IO_H
#define NETFRAC_IO_H

#include <stdint.h>
#include <stdio.h>

#include "netfrac/config.h"
#include "netfrac/decay.h"
#include "netfrac/puretest.h"
#include "netfrac/strand.h"

/* Add a number (NAN/inf -> null), an integer or a string to the cJSON
 * object obj; a NULL obj or a failed add sets *oom. */
void nf_io_json_num(void *obj, const char *name, double v, int *oom);
void nf_io_json_int(void *obj, const char *name, int64_t v, int *oom);
void nf_io_json_str(void *obj, const char *name, const char *v, int *oom);

/* A new JSON document opening {"netfrac": version, "command": command (left
 * out when NULL), "case": every key of c}: a cJSON object, NULL on out of
 * memory; a failed add of "netfrac" or "command" sets *oom. */
void *nf_io_json_document(const char *command, const nf_case *c, int *oom);

/* Add "derived" (law, reference, f_f, L_f, L0, K1, K2, Lx, k_lin, k0, f_L0,
 * U_strand, table_points) of strand s to the cJSON object root. */
void nf_io_json_derived(void *root, const nf_strand *s, int *oom);

/* Create dir (and parents) if missing. */
int nf_io_mkdir_p(const char *dir);

/* DIR/results.json: {"netfrac": version, "case": <every key>, "derived":
 * {K1, K2, Lx, L0, L_f, f_f, k0, ...}, "results": the fields of results.h
 * (nf_result_fields: gamma0, M, gamma0_over_M, alpha, h_c_over_h0, ...)}; and the
 * curves DIR/notched.csv (h,force,stretch_max) and DIR/unnotched.csv (h,s)
 * when given, and DIR/critical.vtu (the notched sample at h_c) when critical
 * is not NULL. */
int nf_io_write_run(const char *dir, const nf_case *c, const nf_strand *s,
                    const nf_puretest_result *r, const nf_curve *notched,
                    const nf_curve *unnotched, const nf_state *critical);

/* nf_io_write_run() claims dir (nf_io_set_claim, command "run"), writes the
 * files into a staging folder and commits them as a set; the files alone,
 * into dir as it is (each atomically, no set), are nf_io_write_run_files(). */
int nf_io_write_run_files(const char *dir, const nf_case *c, const nf_strand *s,
                          const nf_puretest_result *r, const nf_curve *notched,
                          const nf_curve *unnotched, const nf_state *critical);

/* A network state as a VTK XML unstructured grid (.vtu, ParaView): points at
 * the deformed positions with the displacement as point data; one line cell
 * per strand with cell data force [force], stretch L/L_f (coarse strands:
 * (L/m)/L_f), energy [force*length], broken (0/1) and level. */
int nf_io_write_vtu(const nf_state *st, const nf_strand *s, FILE *fp);

/* Tabulate the strand law as CSV (L,f,k,u) with n rows from L0 (or 0 when
 * prestressed) to L_f, to fp. */
int nf_io_write_strand_csv(const nf_strand *s, int64_t n, FILE *fp);

/* Single files written atomically: atomic_file.h. */

/* ---- netfrac decay (decay_output.c) ---- */
/* Write DIR/decay.csv (the curve), DIR/case.ini (the echo), DIR/decay.png
 * and DIR/decay.svg (the figure) and DIR/results.json ({"netfrac", "command":
 * "decay", "case", "derived", "results": U_strand, U_nonlocal, U_total =
 * their sum (per strand), n_springs, gamma0_over_M, relative_difference,
 * end_distance_over_Lf, relaxation_length_over_Lf, n_loop, spring stiffness, energy
 * balance, steps, ... and the pure-shear summary: fields of results.h}). Temporary names,
 * renamed when all are complete (results.json last); a failure leaves none of them.
 * NF_EIO naming the path, NF_ENOMEM. */
int nf_decay_write(const char *dir, const nf_case *c, const nf_strand *law,
                   const nf_puretest_result *pt, const nf_decay_result *r,
                   const nf_decay_curve *curve);

/* ---- output sets ------------------------------------------------------------
 * An output folder holds the files of one command, listed in its manifest
 * DIR/.netfrac (a header line, "command NAME", "state empty|replacing|complete",
 * "main NAME", then "file NAME" per file; plain names only). Usage:
 *   nf_io_set_claim(&set, dir, "run")   before the work: refuse or own DIR
 *   nf_io_set_stage(&set)               make set.stage; write files there
 *   nf_io_set_commit(&set, "results.json")  swap them in as a set
 *   nf_io_set_end(&set, keep)           always, last
 * A command that fails after its claim calls nf_io_set_end(&set, 0): the
 * previous set goes, so that no earlier results.json stands for this run. */
#define NF_IO_MANIFEST        ".netfrac"
#define NF_IO_MANIFEST_HEADER "netfrac output set 1"
#define NF_IO_STAGE_PREFIX    ".netfrac-new-"
#define NF_IO_SET_MAX         64 /* files in one set */

typedef struct nf_io_set {
    char dir[NF_PATH_MAX];   /* the output folder; "" before a claim, after the end */
    char stage[NF_PATH_MAX]; /* DIR/.netfrac-new-XXXXXX while staged, else "" */
    char command[32];        /* the command that writes the set */
    int made_dir;            /* 1: the claim created DIR */
} nf_io_set;

/* Own dir for command: a missing folder is created, an empty one taken (an
 * empty manifest is written to both); one with a manifest is netfrac's (its
 * stale staging folders are removed; a sweep's folder is refused to other
 * commands and the other way round); a folder holding anything else is
 * refused with NF_EINVAL naming --out and one of its entries. Nothing is
 * written when it fails. */
int nf_io_set_claim(nf_io_set *set, const char *dir, const char *command);
/* Create the staging folder set->stage (NF_EIO on failure). */
int nf_io_set_stage(nf_io_set *set);
/* Swap the staged files in: each is flushed to disk; the manifest lists old
 * and new (state replacing); the old set's files are removed (main first),
 * the new ones renamed in (main_file last, NULL: any order), the manifest
 * lists the new set (state complete). Before the swap starts a failure leaves
 * the old set; during it, neither (the files of both removed, an empty
 * manifest). The staging folder is removed in every case. */
int nf_io_set_commit(nf_io_set *set, const char *main_file);
/* Remove the staging folder, if any. */
void nf_io_set_discard(nf_io_set *set);
/* End the use of the folder: the staging folder goes; keep = 0 removes the
 * previous set too (main file first; removal errors are reported); a manifest
 * of no files alone in its folder is removed, and the folder if the claim
 * made it. Accepts a set that was never claimed. */
int nf_io_set_end(nf_io_set *set, int keep);
/* Mark dir, a folder this process made inside one it owns (a sweep's case
 * folder), as netfrac's for command, whatever it holds: an empty manifest. */
int nf_io_set_adopt(const char *dir, const char *command);
/* claim, stage, write(set.stage, ctx), commit, end(keep): one set in one call. */
int nf_io_write_set(const char *dir, const char *command, const char *main_file,
                    int (*write)(const char *stage, void *ctx), void *ctx);

#endif

/* io.h - result files. Every file is written to a temporary name in the
 * output directory and renamed into place only when complete, so a failed
 * run leaves no half-written results. */
#ifndef NETFRAC_IO_H
#define NETFRAC_IO_H

#include <stdint.h>
#include <stdio.h>

#include "netfrac/config.h"
#include "netfrac/puretest.h"
#include "netfrac/strand.h"

/* Add a number (NAN/inf -> null), an integer or a string to the cJSON
 * object obj; a NULL obj or a failed add sets *oom. */
void nf_io_json_num(void *obj, const char *name, double v, int *oom);
void nf_io_json_int(void *obj, const char *name, int64_t v, int *oom);
void nf_io_json_str(void *obj, const char *name, const char *v, int *oom);

/* Add "derived" (law, reference, f_f, L_f, L0, K1, K2, Lx, k_lin, k0, f_L0,
 * U_strand, table_points) of strand s to the cJSON object root. */
void nf_io_json_derived(void *root, const nf_strand *s, int *oom);

/* Create dir (and parents) if missing. */
int nf_io_mkdir_p(const char *dir);

/* DIR/results.json: {"netfrac": version, "case": <every key>, "derived":
 * {K1, K2, Lx, L0, L_f, f_f, k0, ...}, "results": {gamma0, M, gamma0_over_M,
 * alpha, h_c_over_h0, U_strand, lake_thomas_ratio, nodes, strands, load_steps,
 * newton_iterations, factorizations, wall_time_s, outcome, ...}}; and the
 * curves DIR/notched.csv (h,force,stretch_max) and DIR/unnotched.csv (h,s)
 * when given, and DIR/critical.vtu (the notched sample at h_c) when critical
 * is not NULL. */
int nf_io_write_run(const char *dir, const nf_case *c, const nf_strand *s,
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

/* One output file written atomically: nf_io_temp_open() creates DIR/.NAME.XXXXXX
 * and opens it, nf_io_temp_close() closes it (NF_EIO on any write error),
 * nf_io_temp_commit() renames it to DIR/NAME, and nf_io_temp_discard()
 * removes whatever exists of it: the temporary, or the final file if this
 * nf_io_temp renamed it (to undo a set of files when a later one fails).
 * A file made by another writer under a temporary name can be committed the
 * same way by filling tmp and final and leaving renamed = 0. */
typedef struct nf_io_temp {
    char tmp[NF_PATH_MAX];   /* "" once removed or renamed */
    char final[NF_PATH_MAX]; /* DIR/NAME */
    int renamed;             /* 1 after a successful commit */
} nf_io_temp;
int nf_io_temp_open(const char *dir, const char *name, nf_io_temp *t, FILE **fp);
int nf_io_temp_close(nf_io_temp *t, FILE *fp);
int nf_io_temp_commit(nf_io_temp *t);
void nf_io_temp_discard(nf_io_temp *t);

#endif

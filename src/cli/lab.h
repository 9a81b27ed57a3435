/* lab.h - what the commands for users with lab data (methods.md §8) share
 * (private to cli/): fit-strand, identify and predict. Their files are
 * written to temporary names in the staging folder of an output set (io.h)
 * and swapped into --out only when all of them are complete, so a failed
 * command leaves no half-written outputs. */
#ifndef NETFRAC_CLI_LAB_H
#define NETFRAC_CLI_LAB_H

#include <cjson/cJSON.h>
#include <stdio.h>

#include "netfrac/atomic_file.h"
#include "netfrac/config.h"
#include "netfrac/io.h"
#include "netfrac/lsq.h"

#include "args.h"

#define LAB_MAX_FILES 6   /* output files of one command (plots aside) */
#define CURVE_ROWS    200 /* rows of a fitted curve in plots */

/* The files of one command, written into the staging folder of an output
 * set (io.h) and swapped into --out together. */
typedef struct outset {
    const char *dir; /* the staging folder */
    nf_atomic_file t[LAB_MAX_FILES];
    int n;
    char plot[NF_PATH_MAX]; /* plot base path written (PNG, SVG) or "" */
    nf_io_set set;
} outset;

/* What a lab-data command holds: its arguments, its output folder (refused
 * or owned before the work), the staged set of its files and its JSON
 * document. Zero-initialise; end with lab_close. */
typedef struct lab_run {
    cli_args a;
    nf_io_set out;
    outset o;
    cJSON *root;
} lab_run;
/* A failed command (rc < 0): its staged files discarded; the exit code of rc. */
int lab_fail(lab_run *l, int rc);
/* The end of the command: its output folder ended by end_out (code: the exit
 * code so far), the document and the arguments freed; end_out's exit code. */
int lab_close(lab_run *l, int code);

/* Claim out for command and stage its files (o->dir: the staging folder). */
int out_begin(outset *o, const char *out, const char *command);
/* Open the file name in the staging folder (its handle: o->t[o->n - 1]). */
int out_open(outset *o, const char *name, FILE **fp);
/* root as the JSON file name. */
int out_json(outset *o, const char *name, cJSON *root);
/* The case c as the file case.ini. */
int write_case_ini(outset *o, const nf_case *c);
/* Rename every file into place in the staging folder, then swap the set in
 * (main_file last); on failure nothing of it stays. */
int out_commit(outset *o, const char *main_file);
/* Remove what was written; the staging folder goes. */
void out_discard(outset *o);

/* load_case, and the default orientation (the cell and the alpha table are
 * about z). */
int lab_load_case(const char *path, const cli_args *a, nf_case *c);
/* The case with its strand replaced by the m-FJC law (K1, K2, Lx, L0, f_f). */
int fitted_case(const nf_case *c, double K1, double K2, double Lx, double L0, double f_f,
                nf_case *out);
/* A least-squares fit of cmd that did not converge: the message; returns 3. */
int no_convergence(const char *cmd, const nf_lsq_result *lsq);

#endif

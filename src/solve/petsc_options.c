/* petsc_options.c - the reviewed set of PETSc options a case file may give
 * (petsc_options.h).
 *
 * Method. The text is split at blanks into words. A word that starts with '-'
 * followed by a letter is an option: it must be in allowed[] exactly. Any other word is
 * the value of the option before it (at most one); values use only [A-Za-z0-9_.+-] and so
 * can name no file or viewer (PETSc viewers are "type:path[:format]"). Everything outside
 * this is refused: the list is an allowlist, so an option PETSc adds later is refused
 * until it is reviewed here. */
#include "solve/petsc_options.h"

#include <ctype.h>
#include <stdio.h>
#include <string.h>

/* Linear solver and preconditioner choices and their numerical parameters: none
 * of them reads or writes a file, prints, or starts a program. */
static const char *const allowed[] = {
    "-ksp_type", "-ksp_rtol", "-ksp_atol", "-ksp_divtol", "-ksp_max_it", "-ksp_norm_type",
    "-ksp_gmres_restart", "-ksp_initial_guess_nonzero", "-pc_type",
    "-pc_factor_mat_solver_type", "-pc_factor_mat_ordering_type", "-pc_factor_shift_type",
    "-pc_factor_shift_amount", "-pc_factor_levels", "-pc_gamg_type", "-pc_gamg_threshold",
    "-pc_gamg_agg_nsmooths", "-pc_gamg_square_graph", "-pc_gamg_coarse_eq_limit",
    "-pc_gamg_process_eq_limit", "-pc_gamg_reuse_interpolation",
    "-pc_gamg_esteig_ksp_type", "-pc_gamg_esteig_ksp_max_it", "-pc_mg_levels",
    "-pc_mg_cycle_type", "-mg_levels_ksp_type", "-mg_levels_ksp_max_it",
    "-mg_levels_pc_type", "-mg_coarse_ksp_type", "-mg_coarse_pc_type", "-pc_hypre_type",
    "-pc_hypre_boomeramg_strong_threshold", "-pc_hypre_boomeramg_max_iter",
    "-pc_hypre_boomeramg_coarsen_type", "-pc_hypre_boomeramg_interp_type",
    "-pc_hypre_boomeramg_relax_type_all", "-pc_hypre_boomeramg_agg_nl",
    "-mat_partitioning_type",
    /* MUMPS: numerical controls only; ICNTL(1-4)
       choose output streams and verbosity (a
       stream is a file fort.N), ICNTL(22) writes
       out-of-core files: refused */
    "-mat_mumps_icntl_6", "-mat_mumps_icntl_7", "-mat_mumps_icntl_8",
    "-mat_mumps_icntl_10", "-mat_mumps_icntl_12", "-mat_mumps_icntl_13",
    "-mat_mumps_icntl_14", "-mat_mumps_icntl_23", "-mat_mumps_icntl_24",
    "-mat_mumps_icntl_28", "-mat_mumps_icntl_29", "-mat_mumps_cntl_1",
    "-mat_mumps_cntl_2", "-mat_mumps_cntl_3", "-mat_mumps_cntl_4", "-mat_mumps_cntl_5",
    NULL};

static int is_allowed(const char *w, size_t len) {
    for (int i = 0; allowed[i]; i++)
        if (strlen(allowed[i]) == len && !strncmp(allowed[i], w, len)) return 1;
    return 0;
}

static int is_option(const char *w) {
    return w[0] == '-' && isalpha((unsigned char)w[1]);
}

static int plain_value(const char *w, size_t len) {
    for (size_t i = 0; i < len; i++) {
        unsigned char ch = (unsigned char)w[i];
        if (!isalnum(ch) && ch != '_' && ch != '.' && ch != '+' && ch != '-') return 0;
    }
    return 1;
}

const char *nf_petsc_options_allowed(void) {
    static char line[2048];
    if (line[0]) return line;
    size_t used = 0;
    for (int i = 0; allowed[i] && used < sizeof line; i++)
        used += (size_t)snprintf(line + used, sizeof line - used, "%s%s", i ? ", " : "",
                                 allowed[i]);
    return line;
}

int nf_petsc_options_check(const char *text, char *why, size_t n) {
    const char *p = text;
    int after_option = 0; /* the previous word was an option without a value yet */
    while (*p) {
        p += strspn(p, " \t");
        if (!*p) break;
        size_t len = strcspn(p, " \t");
        if (is_option(p)) {
            if (!is_allowed(p, len)) {
                snprintf(why, n,
                         "option '%.*s' is not allowed in a case file (allowed: %s; "
                         "other PETSc options may be typed on the command line)",
                         (int)(len > 80 ? 80 : len), p, nf_petsc_options_allowed());
                return -1;
            }
            after_option = 1;
        } else if (!after_option) {
            snprintf(why, n,
                     "'%.*s' is not an option (words start with '-') nor its value",
                     (int)(len > 80 ? 80 : len), p);
            return -1;
        } else if (!plain_value(p, len)) {
            snprintf(why, n,
                     "value '%.*s' may contain only letters, digits and _ . + - (no "
                     "viewer or file)",
                     (int)(len > 80 ? 80 : len), p);
            return -1;
        } else {
            after_option = 0;
        }
        p += len;
    }
    return 0;
}

/* petsc_runtime.c - PETSc as a process sees it: its options taken from the
 * command line, the rank and the number of ranks, PetscInitialize with the
 * case's options and the command line's, PetscFinalize (petsc_backend.h,
 * petsc_options.h). The backend itself is petsc_backend.c. Built without
 * PETSc, the rank and size come from the launcher's environment and the
 * rest are no-ops.
 */
#include "netfrac/petsc_backend.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "netfrac/status.h"
#include "solve/petsc_options.h"

static char cli_options[4096]; /* PETSc options taken from the command line */
static int cli_overflow;       /* 1: they did not fit cli_options (refused) */

static int env_int(const char *const *names, int fallback) {
    for (int i = 0; names[i]; i++) {
        const char *v = getenv(names[i]);
        if (v && v[0]) return atoi(v);
    }
    return fallback;
}
static const char *const rank_env[] = {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK",
                                       "SLURM_PROCID", NULL};
static const char *const size_env[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "SLURM_NTASKS",
                                       NULL};

#ifndef NF_HAVE_PETSC

int nf_petsc_available(void) {
    return 0;
}
void nf_petsc_take_options(int *argc, char **argv) {
    (void)argc, (void)argv, (void)cli_options, (void)cli_overflow;
}
int nf_petsc_rank(void) {
    return env_int(rank_env, 0);
}
int nf_petsc_size(void) {
    return env_int(size_env, 1);
}
void nf_petsc_finalize(void) {}

#else /* NF_HAVE_PETSC */

#include <petscksp.h>

static int we_initialised; /* this process called PetscInitialize */

int nf_petsc_available(void) {
    return 1;
}

/* PETSc option families a user may pass on the command line. */
static int is_petsc_option(const char *a) {
    static const char *const prefix[] = {"-ksp_",   "-pc_",     "-mat_", "-mg_",
                                         "-sub_",   "-log_",    "-info", "-options_",
                                         "-malloc", "-memory_", NULL};
    if (a[0] != '-' || a[1] == '-') return 0;
    for (int i = 0; prefix[i]; i++)
        if (!strncmp(a, prefix[i], strlen(prefix[i]))) return 1;
    return 0;
}

/* A value follows unless the next word is another option (numbers count as
 * values: -ksp_rtol -1 is not a thing, but 1e-12 is). */
static int is_value(const char *a) {
    if (!a) return 0;
    size_t n = strlen(a);
    if (n > 4 && !strcmp(a + n - 4, ".ini")) return 0; /* the case file */
    if (a[0] != '-') return 1;
    return (a[1] >= '0' && a[1] <= '9') || a[1] == '.';
}

void nf_petsc_take_options(int *argc, char **argv) {
    int w = 0;
    size_t used = strlen(cli_options);
    for (int i = 0; i < *argc; i++) {
        if (!is_petsc_option(argv[i])) {
            argv[w++] = argv[i];
            continue;
        }
        int take = 1 + (i + 1 < *argc && is_value(argv[i + 1]));
        for (int k = 0; k < take; k++) {
            size_t len = strlen(argv[i + k]) + 1; /* " word" */
            if (cli_overflow || used + len >= sizeof cli_options) {
                cli_overflow = 1; /* refused when PETSc starts, never cut */
                continue;
            }
            snprintf(cli_options + used, sizeof cli_options - used, " %s", argv[i + k]);
            used += len;
        }
        i += take - 1;
    }
    *argc = w;
}

int nf_petsc_rank(void) {
    PetscBool init = PETSC_FALSE;
    PetscInitialized(&init);
    if (init) {
        int r;
        MPI_Comm_rank(PETSC_COMM_WORLD, &r);
        return r;
    }
    return env_int(rank_env, 0);
}

int nf_petsc_size(void) {
    PetscBool init = PETSC_FALSE;
    PetscInitialized(&init);
    if (init) {
        int s;
        MPI_Comm_size(PETSC_COMM_WORLD, &s);
        return s;
    }
    return env_int(size_env, 1);
}

void nf_petsc_finalize(void) {
    if (we_initialised) PetscFinalize();
    we_initialised = 0;
}

/* PetscInitialize with an argv made of the case's petsc_options and the
 * command line's (later words win; -log_view and friends must be there at
 * initialisation). PETSC_OPTIONS is read by PETSc itself. */
int nf__petsc_initialise(const nf_solver_params *sp) {
    PetscBool init = PETSC_FALSE;
    PetscInitialized(&init);
    if (init) return NF_OK;
    char why[2560]; /* the case's options were checked at parsing: again, in case */
    if (nf_petsc_options_check(sp->petsc_options, why, sizeof why) < 0)
        return nf_error(NF_EINVAL, "solver.petsc_options = '%s': %s", sp->petsc_options,
                        why);
    static char words[sizeof cli_options + sizeof sp->petsc_options + 2];
    static char *args[512];
    int n = 0;
    snprintf(words, sizeof words, "%s %s", sp->petsc_options, cli_options);
    if (cli_overflow)
        return nf_error(NF_EINVAL,
                        "the PETSc options on the command line are longer than "
                        "%zu characters (allowed at most that)",
                        sizeof cli_options - 1);
    args[n++] = "netfrac";
    char *w = strtok(words, " \t");
    for (; w && n < 511; w = strtok(NULL, " \t"))
        args[n++] = w;
    if (w)
        return nf_error(NF_EINVAL, "solver.petsc_options and the command line's PETSc "
                                   "options: more than 510 words (allowed at most 510)");
    args[n] = NULL;
    int argc = n;
    char **argv = args;
    if (PetscInitialize(&argc, &argv, NULL, NULL))
        return nf_error(NF_ESOLVER, "PETSc could not be initialised (MPI)");
    we_initialised = 1;
    return NF_OK;
}

#endif /* NF_HAVE_PETSC */

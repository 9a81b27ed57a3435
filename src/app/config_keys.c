/* config_keys.c - the key table of the case: every {section, key, type,
 * offset into nf_case, default as text, unit, allowed range or choices,
 * meaning}, and how a key, its value and its range read as text (config.h,
 * config_keys.h). Which [strand] keys each law takes is the table of the laws
 * (law/law.h: nf__laws).
 */
#include "app/config_keys.h"

#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "netfrac/status.h"
#include "solve/petsc_options.h"

/* Enums are stored through an int: they must have its size. */
_Static_assert(sizeof(nf_law_kind) == sizeof(int), "enum size");
_Static_assert(sizeof(nf_reference) == sizeof(int), "enum size");
_Static_assert(sizeof(nf_lattice_kind) == sizeof(int), "enum size");

static const char *const reference_names[] = {"stress-free", "prestressed", NULL};
static const char *const lattice_names[] = {
    "triangular", "square", "hexagonal", "simple_cubic", "bcc", "diamond", NULL};
const char *const nf__case_z_faces_names[] = {"periodic", "free", NULL};
static const char *const coarse_names[] = {"off", "auto", NULL};
static const char *const backend_names[] = {"cholmod", "petsc", NULL};
static const char *const petsc_solver_names[] = {"direct", "iterative", NULL};
_Static_assert(NF_REF_PRESTRESSED == 1 && NF_LATTICE_DIAMOND == 5 && NF_Z_FREE == 1,
               "name tables follow the enums");

#define ANY                                                                              \
    { -INFINITY, INFINITY, 0, 0 }
#define GT(a)                                                                            \
    { (a), INFINITY, 0, 0 }
#define GE(a)                                                                            \
    { (a), INFINITY, 1, 0 }
#define OO(a, b)                                                                         \
    { (a), (b), 0, 0 }
#define OC(a, b)                                                                         \
    { (a), (b), 0, 1 }
#define CC(a, b)                                                                         \
    { (a), (b), 1, 1 }
#define OFF(m) offsetof(nf_case, m)
#define KD(s, k, m, def, unit, rng, what)                                                \
    { s, k, KT_DOUBLE, OFF(m), 0, def, unit, rng, NULL, 0, what }
#define KDA(s, k, m, unit, rng, what)                                                    \
    { s, k, KT_DOUBLE, OFF(m), 0, NULL, unit, rng, NULL, KF_AUTO, what }
#define KI(s, k, m, def, unit, rng, what)                                                \
    { s, k, KT_INT64, OFF(m), 0, def, unit, rng, NULL, 0, what }
#define KB(s, k, m, def, what)                                                           \
    { s, k, KT_BOOL, OFF(m), 0, def, "-", ANY, NULL, 0, what }
#define KE(s, k, m, def, names, what)                                                    \
    { s, k, KT_ENUM, OFF(m), 0, def, "-", ANY, names, 0, what }
#define KT(s, k, m, def, what)                                                           \
    { s, k, KT_TRIPLE, OFF(m), 0, def, "-", ANY, NULL, 0, what }
#define KS(s, k, m, def, flags, what)                                                    \
    {                                                                                    \
        s, k, KT_STRING, OFF(m), sizeof(((nf_case *)0)->m), def, "-", ANY, NULL, flags,  \
            what                                                                         \
    }

/* Bounds of the strand's lengths: the results are invariant under a change of
 * units, so a length is limited only by the floating-point range. Any
 * consistent unit set (a strand of nm in m, of m in nm, ...) lies far inside
 * [1e-30, 1e30]; at those extremes a run still gives the same alpha, while
 * beyond them products of a few lengths and forces leave the double range
 * (1e+-308) and the lattice coordinates overflow. */
#define LENGTH_RANGE CC(1e-30, 1e30)
/* stretch_f = L_f / L0 > 1: at most 1e6 (a rupture stretch of a million is no
 * strand; the sample would have to be stretched as far, far beyond
 * solver.h_max_over_h0, and L0 = L_f / stretch_f leaves the range) */
#define STRETCH_RANGE OC(1, 1e6)
/* Forces (f_f, K1, K2) likewise: any unit set lies inside [1e-30, 1e30]
 * (f_f = 1e308 overflowed the solver, 1e-320 is subnormal; both ended in
 * "diverged"). */
#define FORCE_RANGE CC(1e-30, 1e30)
/* K2/K1 of real strands is 1 to 1e5 (1 nearly linear, 1e4 extreme strain
 * stiffening); [1e-6, 1e12] runs to the same alpha at its ends, beyond it K1
 * or K2 leave the floating-point range (1e308 diverged; 1e-300 gave K1 = 0). */
#define NONLINEARITY_RANGE CC(1e-6, 1e12)

const key_def nf__case_keys[] = {
    KS("case", "name", name, "default", 0, "label of the run in the outputs"),

    KE("strand", "law", strand.law, "mfjc", nf__law_names,
       "force-length law: m-FJC, Hookean, or a tabulated curve"),
    KE("strand", "reference", strand.reference, "stress-free", reference_names,
       "force at L0: none (law in L - L0) or the raw law at L0"),
    KD("strand", "f_f", strand.f_f, "1", "force", FORCE_RANGE,
       "rupture force (table: default the last tabulated force)"),
    KD("strand", "L_f", strand.L_f, "1", "length", LENGTH_RANGE,
       "strand length at rupture"),
    KD("strand", "nonlinearity", strand.nonlinearity, "100", "-", NONLINEARITY_RANGE,
       "m-FJC K2/K1: 1 nearly linear, 1e4 extreme strain stiffening"),
    KD("strand", "Lx_over_Lf", strand.Lx_over_Lf, "0.5", "-", GT(0),
       "m-FJC crossover length Lx / L_f"),
    KD("strand", "K1", strand.K1, NULL, "force", FORCE_RANGE,
       "m-FJC entropic force; K1, K2, Lx replace nonlinearity, Lx_over_Lf, L_f"),
    KD("strand", "K2", strand.K2, NULL, "force", FORCE_RANGE, "m-FJC stretching force"),
    KD("strand", "Lx", strand.Lx, NULL, "length", LENGTH_RANGE, "m-FJC crossover length"),
    KD("strand", "stretch_f", strand.stretch_f, "6", "-", STRETCH_RANGE,
       "L_f / L0; give this or L0"),
    KD("strand", "L0", strand.L0, NULL, "length", LENGTH_RANGE,
       "initial strand length = lattice spacing; replaces stretch_f"),
    KS("strand", "table", table_path, NULL, KF_PATH,
       "law = table: CSV of length,force (relative to the case file; <= 64 MiB)"),
    KD("strand", "table_length_unit", strand.table_length_unit, "1", "-", GT(0),
       "factor: table length -> case length unit"),
    KD("strand", "table_force_unit", strand.table_force_unit, "1", "-", GT(0),
       "factor: table force -> case force unit"),

    KE("network", "lattice", lattice.kind, "triangular", lattice_names,
       "2D (smallest loop 3, 4, 6 strands) or 3D lattice (4, 4, 6)"),
    KI("network", "layers", lattice.layers, "40", "-", CC(4, 100000),
       "strand layers in the sample height h0"),
    KD("network", "width_ratio", lattice.width_ratio, "2", "-", GT(0), "w0 / h0"),
    KD("network", "angle", lattice.angle, "0", "degrees", ANY,
       "lattice rotation, counter-clockwise"),
    KD("network", "notch", lattice.notch, "0.5", "-", OO(0, 1), "crack length / w0"),
    KI("network", "thickness", lattice.thickness, "1", "-", CC(1, 100000),
       "3D: thickness t0 in periods along the front z (a cube cell for [0 0 1]); 2D: "
       "only 1"),
    KE("network", "z_faces", lattice.z_faces, "periodic", nf__case_z_faces_names,
       "3D: z faces periodic (an infinitely thick sample) or free; 2D: only periodic"),
    KT("network", "crack_plane", lattice.plane, "0 1 0",
       "3D: crack plane (h k l) of the cubic axes, the sample's y plane"),
    KT("network", "crack_front", lattice.front, "0 0 1",
       "3D: crack front [u v w] (in the crack plane), the sample's z axis"),
    KE("network", "coarse", coarse_mode, "off", coarse_names,
       "coarse-grain far from the crack tip (angle 0; 3D: one periodic cell thick)"),
    KDA("network", "coarse_fine_radius", coarse.fine_radius, "L0", GE(1),
        "coarse: half-size of the fully resolved box around the crack tip, >= 24 "
        "(validated; not given: 24; strands stiffening over 100-fold: triangular and "
        "square 24 with bands, simple cubic 96, bcc/diamond 48, honeycomb 24)"),
    KDA("network", "coarse_level_width", coarse.level_width, "-", GE(2),
        "coarse: cells of each level between transitions, >= 8 (validated; not "
        "given: 8; strands stiffening over 100-fold: triangular and square 8 with "
        "bands, simple cubic 32, bcc/diamond and honeycomb 16)"),
    KDA("network", "coarse_band_along", coarse.band_along, "-", GE(0),
        "coarse, triangular and square: reach of the bands along the tip's rays, "
        "in units of R_l (0: no bands, either key, and the box quadrupled for strands "
        "stiffening over 100-fold; not given: 8 for such strands when neither the "
        "fine radius nor the level width is given, else 0)"),
    KDA("network", "coarse_band_across", coarse.band_across, "-", GE(0),
        "coarse, triangular and square: half-width of the bands across the tip's "
        "rays, in units of R_l (0: no bands; not given: as coarse_band_along, with "
        "0.25 triangular, 0.5 square)"),
    KI("network", "coarse_max_level", coarse.max_level, "12", "-", CC(0, 24),
       "coarse: coarsest level (strand spacing 2^level L0), <= 12 (validated)"),

    KD("solver", "newton_tol", solver.newton_tol, "1e-10", "-", GT(0),
       "Newton stops when max|dx| < newton_tol * L0"),
    KD("solver", "residual_tol", solver.residual_tol, "1e-9", "-", GT(0),
       "... and max|F| < residual_tol * f_f (methods §4 for floppy steps)"),
    KI("solver", "max_newton", solver.max_newton, "100", "-", GE(1),
       "Newton iterations per load step before the step is cut"),
    KD("solver", "dh_initial", solver.dh_initial, "0.01", "-", GT(0),
       "first load step / h0"),
    KD("solver", "dh_max", solver.dh_max, "0.25", "-", GT(0), "largest load step / h0"),
    KD("solver", "dh_min", solver.dh_min, "1e-7", "-", GT(0),
       "smallest load step / h0 before giving up"),
    KD("solver", "hc_tol", solver.hc_tol, "1e-8", "-", OC(0, 1e-6),
       "relative tolerance on the critical height h_c"),
    KD("solver", "h_max_over_h0", solver.h_max_over_h0, "20", "-", GT(1),
       "give up if nothing breaks below this stretch h/h0"),
    KI("solver", "threads", solver.threads, "0", "-", GE(0),
       "worker threads (0 = all cores)"),
    KD("solver", "checkpoint_every", solver.checkpoint_every, "60", "s", CC(0, 1e9),
       "run: seconds of wall time between checkpoints (0 = only on SIGTERM/SIGINT)"),
    KE("solver", "backend", solver.backend, "cholmod", backend_names,
       "equilibrium solver: CHOLMOD here, or PETSc over the MPI ranks"),
    KE("solver", "petsc_solver", solver.petsc_solver, "direct", petsc_solver_names,
       "petsc: MUMPS Cholesky with inertia, or CG + GAMG"),
    KS("solver", "petsc_options", solver.petsc_options, "", KF_PETSC,
       "petsc: solver options from a reviewed set, e.g. -ksp_rtol 1e-12 -pc_type hypre"),

    KB("output", "curves", write_curves, "true", "write notched.csv, unnotched.csv"),
    KB("output", "vtk", write_vtk, "false",
       "write critical.vtu: the notched sample at h_c (ParaView)"),

    KD("decay", "stiffness", decay.stiffness, "1000", "-", GT(0),
       "spring stiffness / the bridging strand's dF/dL at h_c"),
    KD("decay", "force_tol", decay.force_tol, "1e-3", "-", OO(0, 1),
       "stop when the spring force < force_tol * f_f"),
    KD("decay", "max_distance", decay.max_distance, "10", "-", GT(1),
       "... or the strand ends are max_distance * L_f apart"),
    KD("decay", "df_max", decay.df_max, "0.05", "-", OC(0, 0.5),
       "target force change per step / max(F, 0.05 f_f)"),
    KD("decay", "step_max", decay.step_max, "0.05", "-", GT(0),
       "largest step of the spring's rest length / L_f"),
    KD("decay", "step_min", decay.step_min, "1e-9", "-", GT(0),
       "smallest step / L_f before giving up"),
};
const int nf__case_nkeys = (int)(sizeof nf__case_keys / sizeof nf__case_keys[0]);
_Static_assert(sizeof nf__case_keys / sizeof nf__case_keys[0] <= NF_CASE_KEYS_MAX,
               "nf_case.given");

static const char *const sections[] = {"case",   "strand", "network",
                                       "solver", "output", "decay"};
#define NSECTIONS ((int)(sizeof sections / sizeof sections[0]))

/* ---- keys and values as text ------------------------------------------ */

int nf__case_find_key(const char *section, const char *key) {
    for (int i = 0; i < nf__case_nkeys; i++)
        if (!strcmp(nf__case_keys[i].section, section) &&
            !strcmp(nf__case_keys[i].key, key))
            return i;
    return -1;
}

/* Shortest text that reads back to v ("100", not "1e+02"). */
void nf__case_fmt_double(double v, char *buf, size_t n) {
    if (isfinite(v) && v == floor(v) && fabs(v) < 1e15) {
        snprintf(buf, n, "%.0f", v);
        return;
    }
    for (int p = 1; p <= 17; p++) {
        snprintf(buf, n, "%.*g", p, v);
        if (strtod(buf, NULL) == v) return;
    }
}

/* "> 0", "in (0, 1)", "in [4, 100000]", "any finite" */
void nf__case_allowed_text(const key_def *k, char *buf, size_t n) {
    char lo[32], hi[32];
    size_t used = 0;
    buf[0] = '\0';
    if (k->type == KT_BOOL) {
        snprintf(buf, n, "true|false");
        return;
    }
    if (k->type == KT_ENUM) {
        for (int j = 0; k->choices[j]; j++)
            used += (size_t)snprintf(buf + used, used < n ? n - used : 0, "%s%s",
                                     j ? "|" : "", k->choices[j]);
        return;
    }
    if (k->type == KT_STRING) {
        snprintf(buf, n, "%s",
                 (k->flags & KF_PATH)    ? "a file path or empty"
                 : (k->flags & KF_PETSC) ? "PETSc solver options of a reviewed set"
                                         : "text");
        return;
    }
    if (k->type == KT_TRIPLE) {
        snprintf(buf, n, "3 integers in [-%d, %d], not all 0", NF_INDEX_MAX,
                 NF_INDEX_MAX);
        return;
    }
    nf__case_fmt_double(k->r.lo, lo, sizeof lo);
    nf__case_fmt_double(k->r.hi, hi, sizeof hi);
    if (isinf(k->r.lo) && isinf(k->r.hi))
        snprintf(buf, n, "any finite");
    else if (isinf(k->r.hi))
        snprintf(buf, n, "%s %s", k->r.lo_incl ? ">=" : ">", lo);
    else if (isinf(k->r.lo))
        snprintf(buf, n, "%s %s", k->r.hi_incl ? "<=" : "<", hi);
    else
        snprintf(buf, n, "in %c%s, %s%c", k->r.lo_incl ? '[' : '(', lo, hi,
                 k->r.hi_incl ? ']' : ')');
}

/* "a positive real, unit: force", "an integer in [4, 100000]", ... */
static void expected_text(const key_def *k, char *buf, size_t n) {
    char a[160];
    nf__case_allowed_text(k, a, sizeof a);
    const char *unit = strcmp(k->unit, "-") ? k->unit : NULL;
    if (k->type == KT_DOUBLE) {
        int positive = k->r.lo == 0 && !k->r.lo_incl && isinf(k->r.hi);
        if (positive)
            snprintf(buf, n, "a positive real");
        else if (!strcmp(a, "any finite"))
            snprintf(buf, n, "a finite real");
        else
            snprintf(buf, n, "a real %s", a);
    } else if (k->type == KT_INT64) {
        snprintf(buf, n, "an integer %s", a);
    } else {
        snprintf(buf, n, "%s", a);
    }
    if (unit) {
        size_t used = strlen(buf);
        snprintf(buf + used, n - used, ", unit: %s", unit);
    }
}

int nf__case_in_range(const range *r, double v) {
    int lo_ok = r->lo_incl ? v >= r->lo : v > r->lo;
    int hi_ok = r->hi_incl ? v <= r->hi : v < r->hi;
    return lo_ok && hi_ok;
}

int nf__case_bad_value(const key_def *k, const char *text, const char *why) {
    char exp[200];
    expected_text(k, exp, sizeof exp);
    return nf_error(NF_EINVAL, "%s.%s = '%s': %s (expected %s)", k->section, k->key, text,
                    why, exp);
}

/* 1 if a path reads back from an INI line as it was written: no control
 * characters, no ';' or '#' (comments), no space at either end. */
int nf__case_path_text_ok(const char *p) {
    size_t n = strlen(p);
    if (n && (p[0] == ' ' || p[n - 1] == ' ')) return 0;
    for (; *p; p++)
        if ((unsigned char)*p < 0x20 || *p == 0x7f || *p == ';' || *p == '#') return 0;
    return 1;
}

/* solver.petsc_options: only the reviewed set (petsc_options.h). */
int nf__case_check_petsc(const key_def *k, const char *text) {
    char why[2560];
    if (nf_petsc_options_check(text, why, sizeof why) < 0)
        return nf_error(NF_EINVAL, "%s.%s = '%s': %s", k->section, k->key, text, why);
    return NF_OK;
}

int nf__case_unknown_key(const char *section, const char *key) {
    char list[512];
    size_t used = 0;
    int sec_known = 0;
    const char *hint = NULL;
    list[0] = '\0';
    for (int i = 0; i < NSECTIONS; i++)
        if (!strcmp(sections[i], section)) sec_known = 1;
    if (!sec_known) {
        for (int i = 0; i < NSECTIONS; i++)
            used += (size_t)snprintf(list + used, sizeof list - used, "%s%s",
                                     i ? ", " : "", sections[i]);
        if (!section[0])
            return nf_error(NF_EINVAL,
                            "key '%s' is outside any section (valid sections: %s)", key,
                            list);
        return nf_error(NF_EINVAL, "unknown section [%s] in '%s.%s' (valid sections: %s)",
                        section, section, key, list);
    }
    for (int i = 0; i < nf__case_nkeys; i++) {
        if (strcmp(nf__case_keys[i].section, section)) continue;
        if (!strcasecmp(nf__case_keys[i].key, key)) hint = nf__case_keys[i].key;
        if (used < sizeof list)
            used += (size_t)snprintf(list + used, sizeof list - used, "%s%s",
                                     used ? ", " : "", nf__case_keys[i].key);
    }
    if (hint)
        return nf_error(NF_EINVAL,
                        "unknown key '%s.%s' (did you mean '%s.%s'? valid keys in [%s]: "
                        "%s)",
                        section, key, section, hint, section, list);
    return nf_error(NF_EINVAL, "unknown key '%s.%s' (valid keys in [%s]: %s)", section,
                    key, section, list);
}

int nf__case_strand_member(const key_def *k) {
    return k->offset >= OFF(strand) && k->offset < OFF(strand) + sizeof(nf_strand_params);
}

const char *nf__case_value_text(const nf_case *c, int i, char *buf, size_t n) {
    const key_def *k = &nf__case_keys[i];
    const void *v = nf__case_cfield(c, k);
    switch (k->type) {
    case KT_DOUBLE:
        if (isnan(*(const double *)v))
            snprintf(buf, n, "(not given)");
        else
            nf__case_fmt_double(*(const double *)v, buf, n);
        break;
    case KT_INT64:
        snprintf(buf, n, "%lld", (long long)*(const int64_t *)v);
        break;
    case KT_BOOL:
        snprintf(buf, n, "%s", *(const int64_t *)v ? "true" : "false");
        break;
    case KT_ENUM: {
        int e = *(const int *)v, count = 0;
        while (k->choices[count])
            count++;
        snprintf(buf, n, "%s", e >= 0 && e < count ? k->choices[e] : "?");
        break;
    }
    case KT_STRING:
        snprintf(buf, n, "%s", (const char *)v);
        break;
    case KT_TRIPLE: {
        const int *t = v;
        snprintf(buf, n, "%d %d %d", t[0], t[1], t[2]);
        break;
    }
    }
    return buf;
}

const char *nf_case_law_name(int law) {
    const nf__law *l = nf__law_of(law);
    return l ? l->name : "?";
}
const char *nf_case_reference_name(int reference) {
    return reference >= 0 && reference <= NF_REF_PRESTRESSED ? reference_names[reference]
                                                             : "?";
}

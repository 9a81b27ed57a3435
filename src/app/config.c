/* config.c - the case: one key table drives parsing, validation, defaults,
 * the JSON / INI echo and the `netfrac keys` documentation (config.h).
 *
 * Method. keys[] lists every {section, key, type, offset into nf_case,
 * default as text, unit, allowed range or choices, meaning}. A value is read
 * from text by parse_value() (strict: the whole string must be the number,
 * nan/inf rejected) and range-checked against its row before anything is
 * stored, so a failed assignment leaves the case unchanged; a failed file
 * read leaves it unchanged too (the file is read into a copy).
 *
 * Default resolution of [strand] (nf_case_strand_params): c->given records
 * which keys the user set. The defaults of keys that do not belong to the
 * chosen parametrisation are dropped (NAN): K1/K2/Lx given -> no default
 * nonlinearity, Lx_over_Lf, L_f; L0 given -> no default stretch_f; law
 * linear -> no nonlinearity, Lx_over_Lf; law table -> no nonlinearity,
 * Lx_over_Lf, L_f, stretch_f, f_f. The resolution is recomputed from the
 * defaults after every assignment, so it does not depend on the order of
 * assignments, and c->strand always holds the resolved parameters.
 *
 * Failure: NF_EINVAL with "section.key = 'value': reason (expected ...)",
 * NF_EIO naming the file, NF_ENOMEM. The INI reader (inih) limits lines to
 * INI_MAX_LINE characters; longer lines are rejected, not split.
 */
#include "netfrac/config.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <ini.h>
#include <limits.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include "netfrac/measured.h"
#include "solve/petsc_options.h"
#include "netfrac/status.h"
#include "netfrac/version.h"

/* Enums are stored through an int: they must have its size. */
_Static_assert(sizeof(nf_law_kind) == sizeof(int), "enum size");
_Static_assert(sizeof(nf_reference) == sizeof(int), "enum size");
_Static_assert(sizeof(nf_lattice_kind) == sizeof(int), "enum size");

/* KT_TRIPLE: three integers (Miller indices), stored as int[3]. */
typedef enum key_type {
    KT_DOUBLE,
    KT_INT64,
    KT_BOOL,
    KT_ENUM,
    KT_STRING,
    KT_TRIPLE
} key_type;

/* Numeric range lo <(=) v <(=) hi; an infinite bound is open. */
typedef struct range {
    double lo, hi;
    unsigned char lo_incl, hi_incl;
} range;

/* KF_PATH: string is a path, resolved against the case file dir; KF_AUTO: a
 * real whose absence (NAN) means "chosen by the program"; KF_PETSC: options
 * for PETSc, only the reviewed set of petsc_options.h */
enum { KF_PATH = 1, KF_AUTO = 2, KF_PETSC = 4 };

typedef struct key_def {
    const char *section, *key;
    key_type type;
    size_t offset;              /* of the value in nf_case */
    size_t size;                /* KT_STRING: buffer size incl. NUL */
    const char *def;            /* default as text; NULL = not given */
    const char *unit;           /* "-" = dimensionless / not a quantity */
    range r;                    /* KT_DOUBLE, KT_INT64 */
    const char *const *choices; /* KT_ENUM: names in enum order, NULL-terminated */
    unsigned flags;             /* KF_* */
    const char *meaning;
} key_def;

static const char *const law_names[] = {"mfjc", "linear", "table", NULL};
static const char *const reference_names[] = {"stress-free", "prestressed", NULL};
static const char *const lattice_names[] = {
    "triangular", "square", "hexagonal", "simple_cubic", "bcc", "diamond", NULL};
static const char *const z_faces_names[] = {"periodic", "free", NULL};
static const char *const coarse_names[] = {"off", "auto", NULL};
static const char *const backend_names[] = {"cholmod", "petsc", NULL};
static const char *const petsc_solver_names[] = {"direct", "iterative", NULL};
_Static_assert(NF_LAW_TABLE == 2 && NF_REF_PRESTRESSED == 1 && NF_LATTICE_DIAMOND == 5 &&
                   NF_Z_FREE == 1,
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

static const key_def keys[] = {
    KS("case", "name", name, "default", 0, "label of the run in the outputs"),

    KE("strand", "law", strand.law, "mfjc", law_names,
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
    KE("network", "z_faces", lattice.z_faces, "periodic", z_faces_names,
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
#define NKEYS ((int)(sizeof keys / sizeof keys[0]))
_Static_assert(sizeof keys / sizeof keys[0] <= NF_CASE_KEYS_MAX, "nf_case.given");

static const char *const sections[] = {"case",   "strand", "network",
                                       "solver", "output", "decay"};
#define NSECTIONS ((int)(sizeof sections / sizeof sections[0]))

/* ---- small helpers ------------------------------------------------------ */

static void *field(nf_case *c, const key_def *k) {
    return (char *)c + k->offset;
}
static const void *cfield(const nf_case *c, const key_def *k) {
    return (const char *)c + k->offset;
}

static int find_key(const char *section, const char *key) {
    for (int i = 0; i < NKEYS; i++)
        if (!strcmp(keys[i].section, section) && !strcmp(keys[i].key, key)) return i;
    return -1;
}

/* Shortest text that reads back to v ("100", not "1e+02"). */
static void fmt_double(double v, char *buf, size_t n) {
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
static void allowed_text(const key_def *k, char *buf, size_t n) {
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
    fmt_double(k->r.lo, lo, sizeof lo);
    fmt_double(k->r.hi, hi, sizeof hi);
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
    allowed_text(k, a, sizeof a);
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

static int in_range(const range *r, double v) {
    int lo_ok = r->lo_incl ? v >= r->lo : v > r->lo;
    int hi_ok = r->hi_incl ? v <= r->hi : v < r->hi;
    return lo_ok && hi_ok;
}

static int bad_value(const key_def *k, const char *text, const char *why) {
    char exp[200];
    expected_text(k, exp, sizeof exp);
    return nf_error(NF_EINVAL, "%s.%s = '%s': %s (expected %s)", k->section, k->key, text,
                    why, exp);
}

/* 1 if a path reads back from an INI line as it was written: no control
 * characters, no ';' or '#' (comments), no space at either end. */
static int path_text_ok(const char *p) {
    size_t n = strlen(p);
    if (n && (p[0] == ' ' || p[n - 1] == ' ')) return 0;
    for (; *p; p++)
        if ((unsigned char)*p < 0x20 || *p == 0x7f || *p == ';' || *p == '#') return 0;
    return 1;
}

/* solver.petsc_options: only the reviewed set (petsc_options.h). */
static int check_petsc_options(const key_def *k, const char *text) {
    char why[2560];
    if (nf_petsc_options_check(text, why, sizeof why) < 0)
        return nf_error(NF_EINVAL, "%s.%s = '%s': %s", k->section, k->key, text, why);
    return NF_OK;
}

/* Strict real: the whole text, finite, no hex. */
static int parse_real(const char *text, double *out) {
    char *end;
    if (!text[0] || strpbrk(text, "xX")) return -1;
    errno = 0;
    double v = strtod(text, &end);
    if (end == text || *end != '\0' || !isfinite(v)) return -1;
    *out = v;
    return 0;
}

static int parse_int64(const char *text, int64_t *out) {
    char *end;
    if (!text[0]) return -1;
    errno = 0;
    long long v = strtoll(text, &end, 10);
    if (end == text || *end != '\0' || errno == ERANGE) return -1;
    *out = (int64_t)v;
    return 0;
}

/* Directory part of path ("." if none). */
static void dir_of(const char *path, char *out, size_t n) {
    const char *slash = strrchr(path, '/');
    if (!slash)
        snprintf(out, n, ".");
    else if (slash == path)
        snprintf(out, n, "/");
    else
        snprintf(out, n, "%.*s", (int)(slash - path), path);
}

/* Parse text for key k and store it at dst (only on success). base_dir
 * resolves relative paths (NULL: keep them as given). */
static int parse_value(const key_def *k, const char *text, void *dst,
                       const char *base_dir) {
    switch (k->type) {
    case KT_DOUBLE: {
        double v;
        if (parse_real(text, &v) < 0) return bad_value(k, text, "not a number");
        if (!in_range(&k->r, v)) return bad_value(k, text, "out of range");
        *(double *)dst = v;
        return NF_OK;
    }
    case KT_INT64: {
        int64_t v;
        if (parse_int64(text, &v) < 0) return bad_value(k, text, "not an integer");
        if (!in_range(&k->r, (double)v)) return bad_value(k, text, "out of range");
        *(int64_t *)dst = v;
        return NF_OK;
    }
    case KT_BOOL:
        if (!strcasecmp(text, "true"))
            *(int64_t *)dst = 1;
        else if (!strcasecmp(text, "false"))
            *(int64_t *)dst = 0;
        else
            return bad_value(k, text, "not a boolean");
        return NF_OK;
    case KT_ENUM:
        for (int j = 0; k->choices[j]; j++) {
            if (!strcmp(text, k->choices[j])) {
                *(int *)dst = j;
                return NF_OK;
            }
        }
        return bad_value(k, text, "unknown value");
    case KT_TRIPLE: {
        int v[3], used = 0;
        const char *q = text;
        for (int j = 0; j < 3; j++) {
            char *end;
            errno = 0;
            long x = strtol(q, &end, 10);
            if (end == q || errno == ERANGE)
                return bad_value(k, text, "not three integers");
            if (x < -NF_INDEX_MAX || x > NF_INDEX_MAX)
                return bad_value(k, text, "out of range");
            v[j] = (int)x, used |= x != 0;
            q = end;
            while (*q == ' ' || *q == '\t' || (*q == ',' && j < 2))
                q++;
        }
        if (*q) return bad_value(k, text, "not three integers");
        if (!used) return bad_value(k, text, "all three are 0");
        memcpy(dst, v, sizeof v);
        return NF_OK;
    }
    case KT_STRING: {
        char *s = dst;
        int n;
        if ((k->flags & KF_PATH) && base_dir && text[0] && text[0] != '/')
            n = snprintf(NULL, 0, "%s/%s", base_dir, text);
        else
            n = (int)strlen(text);
        if (n < 0 || (size_t)n >= k->size) {
            char why[64];
            snprintf(why, sizeof why, "too long (at most %zu characters)", k->size - 1);
            return bad_value(k, text, why);
        }
        if (k->flags & KF_PETSC) NF_TRY(check_petsc_options(k, text));
        if ((k->flags & KF_PATH) && !path_text_ok(text))
            return bad_value(k, text,
                             "a path here may not hold control characters, ';' or '#', "
                             "nor begin or end with a space (the echoed case could not "
                             "be read back)");
        if ((k->flags & KF_PATH) && base_dir && text[0] && text[0] != '/')
            snprintf(s, k->size, "%s/%s", base_dir, text);
        else
            memcpy(s, text, (size_t)n + 1);
        if ((k->flags & KF_PATH) && !path_text_ok(s))
            return bad_value(k, s,
                             "the case file's folder makes a path that holds control "
                             "characters, ';' or '#' (the echoed case could not be read "
                             "back)");
        return NF_OK;
    }
    }
    return nf_error(NF_EINTERNAL, "config: bad key type");
}

static int unknown_key(const char *section, const char *key) {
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
    for (int i = 0; i < NKEYS; i++) {
        if (strcmp(keys[i].section, section)) continue;
        if (!strcasecmp(keys[i].key, key)) hint = keys[i].key;
        if (used < sizeof list)
            used += (size_t)snprintf(list + used, sizeof list - used, "%s%s",
                                     used ? ", " : "", keys[i].key);
    }
    if (hint)
        return nf_error(NF_EINVAL,
                        "unknown key '%s.%s' (did you mean '%s.%s'? valid keys in [%s]: "
                        "%s)",
                        section, key, section, hint, section, list);
    return nf_error(NF_EINVAL, "unknown key '%s.%s' (valid keys in [%s]: %s)", section,
                    key, section, list);
}

/* ---- default resolution ------------------------------------------------- */

static int strand_member(const key_def *k) {
    return k->offset >= OFF(strand) && k->offset < OFF(strand) + sizeof(nf_strand_params);
}

static double default_real(const key_def *k) {
    double v = NAN;
    if (k->def) parse_real(k->def, &v);
    return v;
}

/* Set by the user: recorded in c->given, or (for code that fills the struct
 * directly) a real value that is not NAN and differs from its default, or a
 * non-empty path. */
static int is_given(const nf_case *c, int i) {
    const key_def *k = &keys[i];
    if (c->given[i]) return 1;
    if (k->type == KT_DOUBLE) {
        double v = *(const double *)cfield(c, k);
        double d = default_real(k);
        return !isnan(v) && (isnan(d) || v != d);
    }
    if (k->type == KT_STRING && (k->flags & KF_PATH))
        return ((const char *)cfield(c, k))[0] != '\0';
    return 0;
}

static int given_name(const nf_case *c, const char *key) {
    int i = find_key("strand", key);
    return i >= 0 && is_given(c, i);
}

int nf_case_strand_params(const nf_case *c, nf_strand_params *p) {
    *p = c->strand;
    for (int i = 0; i < NKEYS; i++) { /* non-given reals back to their defaults */
        const key_def *k = &keys[i];
        if (k->type != KT_DOUBLE || !strand_member(k) || is_given(c, i)) continue;
        *(double *)((char *)p + (k->offset - OFF(strand))) = default_real(k);
    }
#define DROP(m)                                                                          \
    do {                                                                                 \
        if (!given_name(c, #m)) p->m = NAN;                                              \
    } while (0)
    if (p->law == NF_LAW_MFJC &&
        (given_name(c, "K1") || given_name(c, "K2") || given_name(c, "Lx"))) {
        DROP(nonlinearity); /* direct parametrisation: L_f = L(f_f) follows */
        DROP(Lx_over_Lf);
        DROP(L_f);
    } else if (p->law == NF_LAW_LINEAR) {
        DROP(nonlinearity);
        DROP(Lx_over_Lf);
    } else if (p->law == NF_LAW_TABLE) {
        DROP(nonlinearity);
        DROP(Lx_over_Lf);
        DROP(L_f);
        DROP(stretch_f);
        DROP(f_f); /* the table's last force */
    }
    if (given_name(c, "L0")) DROP(stretch_f);
#undef DROP
    p->table = c->table_path[0] ? c->table_path : NULL;
    return NF_OK;
}

static void resolve_in_place(nf_case *c) {
    nf_strand_params p;
    nf_case_strand_params(c, &p);
    c->strand = p;
}

int nf_case_is_given(const nf_case *c, const char *section_key) {
    char sec[64];
    const char *dot = strchr(section_key, '.');
    if (!dot || (size_t)(dot - section_key) >= sizeof sec) return 0;
    snprintf(sec, sizeof sec, "%.*s", (int)(dot - section_key), section_key);
    int i = find_key(sec, dot + 1);
    return i >= 0 && is_given(c, i);
}

const char *nf_case_law_name(int law) {
    return law >= 0 && law <= NF_LAW_TABLE ? law_names[law] : "?";
}
const char *nf_case_reference_name(int reference) {
    return reference >= 0 && reference <= NF_REF_PRESTRESSED ? reference_names[reference]
                                                             : "?";
}

/* ---- defaults ------------------------------------------------------------ */

void nf_case_default(nf_case *c) {
    memset(c, 0, sizeof *c);
    for (int i = 0; i < NKEYS; i++) {
        const key_def *k = &keys[i];
        if (k->def)
            parse_value(k, k->def, field(c, k), NULL); /* table defaults are valid */
        else if (k->type == KT_DOUBLE)
            *(double *)field(c, k) = NAN;
        else if (k->type == KT_STRING)
            ((char *)field(c, k))[0] = '\0';
    }
    c->lattice.L0 = NAN; /* filled from the strand */
    resolve_in_place(c);
}

void nf_solver_params_default(nf_solver_params *p) {
    nf_case c;
    nf_case_default(&c);
    *p = c.solver;
}

/* ---- assignments ---------------------------------------------------------- */

static int assign(nf_case *c, const char *section, const char *key, const char *value,
                  const char *base_dir, int *index) {
    int i = find_key(section, key);
    if (i < 0) return unknown_key(section, key);
    NF_TRY(parse_value(&keys[i], value, field(c, &keys[i]), base_dir));
    c->given[i] = 1;
    if (index) *index = i;
    return NF_OK;
}

static void trim(char *s) {
    size_t n = strlen(s), a = 0;
    while (n > 0 &&
           (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\n' || s[n - 1] == '\r'))
        s[--n] = '\0';
    while (s[a] == ' ' || s[a] == '\t')
        a++;
    memmove(s, s + a, n - a + 1);
}

int nf_case_set(nf_case *c, const char *assignment) {
    char sec[64], key[64], value[NF_PATH_MAX];
    const char *eq = strchr(assignment, '=');
    if (!eq)
        return nf_error(NF_EINVAL,
                        "override '%s': expected section.key=value (e.g. strand.f_f=2)",
                        assignment);
    char lhs[160];
    if ((size_t)(eq - assignment) >= sizeof lhs)
        return nf_error(NF_EINVAL, "override '%.60s...': key too long", assignment);
    snprintf(lhs, sizeof lhs, "%.*s", (int)(eq - assignment), assignment);
    trim(lhs);
    if (strlen(eq + 1) >= sizeof value)
        return nf_error(NF_EINVAL, "override '%s': value too long", lhs);
    snprintf(value, sizeof value, "%s", eq + 1);
    trim(value);
    const char *dot = strchr(lhs, '.');
    if (!dot || dot == lhs || !dot[1])
        return nf_error(NF_EINVAL,
                        "override '%s': the key must be section.key (e.g. strand.f_f=2)",
                        assignment);
    if ((size_t)(dot - lhs) >= sizeof sec || strlen(dot + 1) >= sizeof key)
        return unknown_key(lhs, "");
    snprintf(sec, sizeof sec, "%.*s", (int)(dot - lhs), lhs);
    snprintf(key, sizeof key, "%s", dot + 1);
    NF_TRY(assign(c, sec, key, value, NULL, NULL));
    resolve_in_place(c);
    return NF_OK;
}

/* ---- reading a case file ---------------------------------------------------- */

typedef struct read_ctx {
    nf_case *c;
    const char *base_dir;
    int rc;
    unsigned char seen[NF_CASE_KEYS_MAX];
} read_ctx;

static int accept_all(void *user, const char *section, const char *name,
                      const char *value) {
    return 1;
}

static int on_pair(void *user, const char *section, const char *name, const char *value) {
    read_ctx *x = user;
    int i = -1;
    if (x->rc < 0) return 1; /* report the first error only */
    int j = find_key(section, name);
    if (j >= 0 && x->seen[j]) {
        x->rc = nf_error(NF_EINVAL,
                         "%s.%s = '%s': given a second time (or on an indented line, "
                         "which continues the previous value)",
                         section, name, value);
        return 0;
    }
    x->rc = assign(x->c, section, name, value, x->base_dir, &i);
    if (x->rc < 0) return 0;
    x->seen[i] = 1;
    return 1;
}

/* Line n (1-based) of text into out, truncated. */
static void line_of(const char *text, int n, char *out, size_t size) {
    const char *p = text;
    for (int i = 1; i < n && p; i++) {
        p = strchr(p, '\n');
        if (p) p++;
    }
    if (!p) p = "";
    size_t len = strcspn(p, "\r\n");
    if (len > 60) len = 60;
    snprintf(out, size, "%.*s", (int)len, p);
}

#define CASE_FILE_MAX (1 << 20) /* a case file is a few hundred bytes */

int nf_ini_check_lines(const char *text, const char *path, const char *hint) {
    /* inih splits lines longer than INI_MAX_LINE - 2: refuse them instead. */
    int line = 1;
    for (const char *p = text; *p; line++) {
        size_t len = strcspn(p, "\n");
        if (len > INI_MAX_LINE - 3)
            return nf_error(NF_EINVAL, "%s:%d: line longer than %d characters (%s)", path,
                            line, INI_MAX_LINE - 3, hint);
        p += len;
        if (*p) p++;
    }
    return NF_OK;
}

int nf_case_read_file(nf_case *c, const char *path) {
    char dir[NF_PATH_MAX], absdir[PATH_MAX], msg[1024], text[80];
    int rc = NF_OK;
    char *buf = NULL;
    nf_case *tmp = NULL;
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return nf_error(NF_EIO, "cannot open case file '%s': %s", path, strerror(errno));
    buf = malloc(CASE_FILE_MAX + 1);
    tmp = malloc(sizeof *tmp);
    if (!buf || !tmp) {
        rc = nf_error(NF_ENOMEM, "reading case file '%s': out of memory", path);
        goto done;
    }
    size_t n = fread(buf, 1, CASE_FILE_MAX + 1, fp);
    if (ferror(fp)) {
        rc = nf_error(NF_EIO, "cannot read case file '%s': %s", path, strerror(errno));
        goto done;
    }
    if (n > CASE_FILE_MAX) {
        rc = nf_error(NF_EINVAL, "case file '%s' is larger than %d bytes", path,
                      CASE_FILE_MAX);
        goto done;
    }
    buf[n] = '\0';
    if (strlen(buf) != n) {
        rc =
            nf_error(NF_EINVAL, "case file '%s' is not text (contains a NUL byte)", path);
        goto done;
    }
    if ((rc = nf_ini_check_lines(buf, path, "use a shorter or relative path")) < 0)
        goto done;
    int err_line = ini_parse_string(buf, accept_all, NULL); /* syntax only */
    if (err_line > 0) {
        line_of(buf, err_line, text, sizeof text);
        rc = nf_error(NF_EINVAL,
                      "%s:%d: INI syntax error at '%s' (expected [section], key = value "
                      "or a ; comment)",
                      path, err_line, text);
        goto done;
    } else if (err_line < 0) {
        rc = nf_error(NF_ENOMEM, "reading case file '%s': out of memory", path);
        goto done;
    }
    dir_of(path, dir, sizeof dir);
    const char *base = realpath(dir, absdir) ? absdir : dir;
    *tmp = *c;
    read_ctx x = {.c = tmp, .base_dir = base, .rc = NF_OK};
    err_line = ini_parse_string(buf, on_pair, &x);
    if (x.rc < 0) {
        snprintf(msg, sizeof msg, "%s", nf_error_message());
        rc = nf_error(x.rc, "%s:%d: %s", path, err_line, msg);
        goto done;
    }
    *c = *tmp;
    resolve_in_place(c);
done:
    fclose(fp);
    free(buf);
    free(tmp);
    return rc;
}

/* ---- cross-key checks ------------------------------------------------------- */

/* Which [strand] keys each law uses (law and reference: always). */
static int used_by_law(int law, const char *key) {
    static const char *const mfjc[] = {"f_f", "L_f", "nonlinearity", "Lx_over_Lf", "K1",
                                       "K2",  "Lx",  "stretch_f",    "L0",         NULL};
    static const char *const linear[] = {"f_f", "L_f", "stretch_f", "L0", NULL};
    static const char *const table[] = {
        "f_f", "L0", "table", "table_length_unit", "table_force_unit", NULL};
    const char *const *list = law == NF_LAW_MFJC     ? mfjc
                              : law == NF_LAW_LINEAR ? linear
                                                     : table;
    if (!strcmp(key, "law") || !strcmp(key, "reference")) return 1;
    for (int j = 0; list[j]; j++)
        if (!strcmp(list[j], key)) return 1;
    return 0;
}

static const char *value_text(const nf_case *c, int i, char *buf, size_t n) {
    const key_def *k = &keys[i];
    const void *v = cfield(c, k);
    switch (k->type) {
    case KT_DOUBLE:
        if (isnan(*(const double *)v))
            snprintf(buf, n, "(not given)");
        else
            fmt_double(*(const double *)v, buf, n);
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

int nf_case_validate(const nf_case *c) {
    nf_strand_params p;
    char a[64], b[64], d[64];
    nf_case_strand_params(c, &p);
    if (p.law < NF_LAW_MFJC || p.law > NF_LAW_TABLE)
        return nf_error(NF_EINVAL, "strand.law = %d: unknown law", (int)p.law);
    /* the 3D keys of a 2D lattice: only their defaults (which a 2D sample is:
     * unit thickness, no z faces), as old echoes and examples/default.ini give */
    if (nf_lattice_dim(c->lattice.kind) == 2) {
        const char *lat = nf_lattice_name(c->lattice.kind);
        if (is_given(c, find_key("network", "thickness")) && c->lattice.thickness != 1)
            return nf_error(
                NF_EINVAL,
                "network.thickness = '%lld': only a 3D lattice (simple_cubic, "
                "bcc, diamond) has a thickness; network.lattice = %s is 2D "
                "(remove the key, or leave it at 1)",
                (long long)c->lattice.thickness, lat);
        if (is_given(c, find_key("network", "z_faces")) &&
            c->lattice.z_faces != NF_Z_PERIODIC)
            return nf_error(
                NF_EINVAL,
                "network.z_faces = '%s': only a 3D lattice (simple_cubic, bcc, "
                "diamond) has z faces; network.lattice = %s is 2D (remove the "
                "key, or leave it periodic)",
                z_faces_names[c->lattice.z_faces], lat);
    }
    /* coarse layouts only where they were checked against full networks and
     * larger layouts (benchmarks §2: fine radius 24-192 L0, 8-32 cells per
     * level, coarsest level 12): a finer grading gave alpha 0.773 for 0.696 at
     * 64 layers (fine radius 1, width 2, level 24), +11 % and exit 0. The
     * builders take any layout (tests of the coarse-graining itself). */
    if (c->coarse_mode == NF_COARSE_AUTO) {
        if (!isnan(c->coarse.fine_radius) &&
            c->coarse.fine_radius < NF_COARSE_BASE_RADIUS)
            return nf_error(NF_EINVAL,
                            "network.coarse_fine_radius = '%g': below the layouts "
                            "validated against full networks; allowed >= %g [L0] "
                            "(doc/benchmarks.md §2)",
                            c->coarse.fine_radius, NF_COARSE_BASE_RADIUS);
        if (!isnan(c->coarse.level_width) && c->coarse.level_width < NF_COARSE_BASE_WIDTH)
            return nf_error(NF_EINVAL,
                            "network.coarse_level_width = '%g': below the layouts "
                            "validated against full networks; allowed >= %g cells "
                            "(doc/benchmarks.md §2)",
                            c->coarse.level_width, NF_COARSE_BASE_WIDTH);
        int band = (!isnan(c->coarse.band_along) && c->coarse.band_along > 0) ||
                   (!isnan(c->coarse.band_across) && c->coarse.band_across > 0);
        if (band && c->lattice.kind != NF_LATTICE_TRIANGULAR &&
            c->lattice.kind != NF_LATTICE_SQUARE)
            return nf_error(NF_EINVAL,
                            "network.coarse_band_along, coarse_band_across: bands only "
                            "on the triangular and square lattices (network.lattice = "
                            "%s: remove the keys or set them to 0)",
                            nf_lattice_name(c->lattice.kind));
        if (c->coarse.max_level > NF_COARSE_VALIDATED_LEVEL)
            return nf_error(NF_EINVAL,
                            "network.coarse_max_level = '%lld': above the layouts "
                            "validated against full networks; allowed in [0, %d] "
                            "(doc/benchmarks.md §2)",
                            (long long)c->coarse.max_level, NF_COARSE_VALIDATED_LEVEL);
    }
    char unused[768];
    size_t used = 0;
    unused[0] = '\0';
    for (int i = 0; i < NKEYS; i++) { /* all at once: one edit fixes the file */
        if (strcmp(keys[i].section, "strand") || !is_given(c, i)) continue;
        if (used_by_law(p.law, keys[i].key)) continue;
        char v[NF_PATH_MAX];
        if (used < sizeof unused)
            used += (size_t)snprintf(unused + used, sizeof unused - used,
                                     "%sstrand.%s = '%s'", used ? ", " : "", keys[i].key,
                                     value_text(c, i, v, sizeof v));
    }
    if (used)
        return nf_error(
            NF_EINVAL,
            "strand.law = %s does not use %s (remove or comment out, or change "
            "the law)",
            law_names[p.law], unused);
    if (p.law == NF_LAW_MFJC) {
        int direct = given_name(c, "K1") + given_name(c, "K2") + given_name(c, "Lx");
        if (direct > 0 && direct < 3)
            return nf_error(NF_EINVAL,
                            "strand.K1, strand.K2 and strand.Lx go together: missing %s",
                            !given_name(c, "K1")   ? "strand.K1"
                            : !given_name(c, "K2") ? "strand.K2"
                                                   : "strand.Lx");
        if (direct == 3) {
            static const char *const rupture[] = {"nonlinearity", "Lx_over_Lf", "L_f"};
            for (int j = 0; j < 3; j++) {
                if (!given_name(c, rupture[j])) continue;
                char v[64];
                value_text(c, find_key("strand", rupture[j]), v, sizeof v);
                return nf_error(NF_EINVAL,
                                "strand.%s = '%s' given together with strand.K1, K2, Lx: "
                                "give either K1, K2, Lx (and f_f) or nonlinearity, "
                                "Lx_over_Lf, L_f (and f_f)",
                                rupture[j], v);
            }
        }
    }
    if (!isnan(p.stretch_f) && !isnan(p.L0)) {
        fmt_double(p.stretch_f, a, sizeof a);
        fmt_double(p.L0, b, sizeof b);
        return nf_error(NF_EINVAL,
                        "strand.stretch_f = '%s' and strand.L0 = '%s' both given: give "
                        "one (L0 = L_f / stretch_f)",
                        a, b);
    }
    if (p.law == NF_LAW_TABLE) {
        if (!p.table)
            return nf_error(NF_EINVAL, "strand.table: required when strand.law = table "
                                       "(a CSV file of length,force rows)");
        /* a regular file within the reader's size limit, checked before reading */
        NF_TRY(nf_measured_check_file(p.table, "strand.table"));
    }
    const nf_solver_params *s = &c->solver;
    if (!(s->dh_min <= s->dh_initial && s->dh_initial <= s->dh_max)) {
        fmt_double(s->dh_initial, a, sizeof a);
        fmt_double(s->dh_min, b, sizeof b);
        fmt_double(s->dh_max, d, sizeof d);
        return nf_error(NF_EINVAL,
                        "solver.dh_initial = '%s': must lie in [solver.dh_min, "
                        "solver.dh_max] = [%s, %s]",
                        a, b, d);
    }
    if (!(c->decay.step_min <= c->decay.step_max)) {
        fmt_double(c->decay.step_min, a, sizeof a);
        fmt_double(c->decay.step_max, b, sizeof b);
        return nf_error(NF_EINVAL,
                        "decay.step_min = '%s': must not exceed decay.step_max = '%s'", a,
                        b);
    }
    { /* the orientation: a tilt needs a 3D lattice, the front in the plane */
        nf_lattice_params lp = c->lattice;
        nf_lattice_cell cell;
        lp.L0 = 1.0;
        NF_TRY(nf_lattice_cell_of(&lp, &cell));
    }
    /* Values set directly in C bypass the per-key checks: repeat them. */
    for (int i = 0; i < NKEYS; i++) {
        const key_def *k = &keys[i];
        char v[64];
        if (k->type == KT_DOUBLE) {
            double x = *(const double *)cfield(c, k);
            if (isnan(x) && !strand_member(k) && !(k->flags & KF_AUTO))
                return bad_value(k, value_text(c, i, v, sizeof v), "not given");
            if (!isnan(x) && (!isfinite(x) || !in_range(&k->r, x))) {
                fmt_double(x, v, sizeof v);
                return bad_value(k, v, "out of range");
            }
        } else if (k->type == KT_INT64) {
            int64_t x = *(const int64_t *)cfield(c, k);
            if (!in_range(&k->r, (double)x))
                return bad_value(k, value_text(c, i, v, sizeof v), "out of range");
        } else if (k->type == KT_STRING && (k->flags & KF_PETSC)) {
            NF_TRY(check_petsc_options(k, (const char *)cfield(c, k)));
        }
    }
    return NF_OK;
}

/* ---- echo ---------------------------------------------------------------------- */

/* A path key as echoed: the canonical absolute path of the file (realpath),
 * so the echo reads back to the same file from any directory (a path given
 * by --set is relative to the working directory, one read from a file
 * relative to that file's directory); if the file cannot be resolved (gone),
 * the path made absolute against the working directory; if even that does not
 * fit the key or would not read back (a ';' or '#' in a folder's name), the
 * path as stored. */
static void echo_path(const key_def *k, const char *stored, char *buf, size_t n) {
    char real[PATH_MAX], cwd[PATH_MAX];
    int w = -1;
    if (stored[0] && realpath(stored, real))
        w = snprintf(buf, n, "%s", real);
    else if (stored[0] && stored[0] != '/' && getcwd(cwd, sizeof cwd))
        w = snprintf(buf, n, "%s/%s", cwd, stored);
    if (w < 0 || (size_t)w >= n || (size_t)w >= k->size || !path_text_ok(buf))
        snprintf(buf, n, "%s", stored); /* stored passed path_text_ok */
}

static int write_ini(const nf_case *c, FILE *fp, int canonical_paths) {
    char v[NF_PATH_MAX];
    const char *section = "";
    fprintf(fp, "; netfrac %s case: every key with its current value\n", NF_VERSION);
    for (int i = 0; i < NKEYS; i++) {
        const key_def *k = &keys[i];
        if (strcmp(section, k->section)) {
            section = k->section;
            fprintf(fp, "%s[%s]\n", i ? "\n" : "", section);
        }
        value_text(c, i, v, sizeof v);
        if (canonical_paths && (k->flags & KF_PATH))
            echo_path(k, (const char *)cfield(c, k), v, sizeof v);
        int none = (k->type == KT_DOUBLE && isnan(*(const double *)cfield(c, k))) ||
                   ((k->flags & KF_PATH) && !v[0]);
        if (none && (k->flags & KF_AUTO))
            fprintf(fp, "; %s = (not given: chosen by the program)\n", k->key);
        else if (none)
            fprintf(fp, "; %s = (not given)\n", k->key);
        else if (!strcmp(k->section, "strand") && !used_by_law(c->strand.law, k->key))
            fprintf(fp, "; %s = %s   (not used by law = %s)\n", k->key, v,
                    nf_case_law_name(c->strand.law));
        else
            fprintf(fp, "%s = %s\n", k->key, v);
    }
    if (ferror(fp))
        return nf_error(NF_EIO, "writing the case as INI: %s", strerror(errno));
    return NF_OK;
}

int nf_case_write_ini(const nf_case *c, FILE *fp) {
    return write_ini(c, fp, 1);
}

int nf_case_write_ini_stored(const nf_case *c, FILE *fp) {
    return write_ini(c, fp, 0);
}

void nf_case_print_keys(FILE *fp) {
    char a[160], full[64];
    fprintf(fp, "%-25s %-7s %-11s %-7s %-27s %s\n", "key", "type", "default", "unit",
            "allowed", "meaning");
    for (int i = 0; i < NKEYS; i++) {
        const key_def *k = &keys[i];
        static const char *const type_names[] = {"real",   "integer", "bool",
                                                 "choice", "text",    "indices"};
        allowed_text(k, a, sizeof a);
        snprintf(full, sizeof full, "%s.%s", k->section, k->key);
        fprintf(fp, "%-25s %-7s %-11s %-7s %-27s %s\n", full,
                (k->flags & KF_PATH) ? "path" : type_names[k->type],
                k->def ? k->def : "-", k->unit, a, k->meaning);
    }
    fprintf(fp,
            "\nA default of '-' means not given. [strand] defaults that do not belong "
            "to the chosen\nform are dropped: K1/K2/Lx given -> no nonlinearity, "
            "Lx_over_Lf, L_f; L0 given ->\nno stretch_f; law = linear -> no "
            "nonlinearity, Lx_over_Lf; law = table -> only\ntable, the unit factors, "
            "and optionally f_f (default: last tabulated force) and\nL0 (default: "
            "first tabulated length).\n");
}

void *nf_case_to_json(const nf_case *c) {
    cJSON *root = cJSON_CreateObject();
    if (!root) return NULL;
    for (int i = 0; i < NKEYS; i++) {
        const key_def *k = &keys[i];
        const void *v = cfield(c, k);
        cJSON *sec = cJSON_GetObjectItemCaseSensitive(root, k->section);
        if (!sec && !(sec = cJSON_AddObjectToObject(root, k->section))) goto oom;
        cJSON *item = NULL;
        switch (k->type) {
        case KT_DOUBLE: {
            double x = *(const double *)v;
            item = isfinite(x) ? cJSON_AddNumberToObject(sec, k->key, x)
                               : cJSON_AddNullToObject(sec, k->key);
            break;
        }
        case KT_INT64:
            item = cJSON_AddNumberToObject(sec, k->key, (double)*(const int64_t *)v);
            break;
        case KT_BOOL:
            item = cJSON_AddBoolToObject(sec, k->key, *(const int64_t *)v != 0);
            break;
        case KT_ENUM: {
            char name[32];
            item =
                cJSON_AddStringToObject(sec, k->key, value_text(c, i, name, sizeof name));
            break;
        }
        case KT_STRING: {
            char path[NF_PATH_MAX];
            if (k->flags & KF_PATH) echo_path(k, (const char *)v, path, sizeof path);
            item = ((k->flags & KF_PATH) && !((const char *)v)[0])
                       ? cJSON_AddNullToObject(sec, k->key)
                       : cJSON_AddStringToObject(
                             sec, k->key, (k->flags & KF_PATH) ? path : (const char *)v);
            break;
        }
        case KT_TRIPLE:
            item = cJSON_CreateIntArray((const int *)v, 3);
            if (item && !cJSON_AddItemToObject(sec, k->key, item)) {
                cJSON_Delete(item);
                item = NULL;
            }
            break;
        }
        if (!item) goto oom;
    }
    return root;
oom:
    cJSON_Delete(root);
    return NULL;
}

/* ---- the hash of what can change a result -------------------------------- */

/* Keys that cannot change a result: not part of nf_case_hash. */
static int id_excluded(const char *section, const char *key) {
    return (!strcmp(section, "case") && !strcmp(key, "name")) ||
           (!strcmp(section, "solver") &&
            (!strcmp(key, "threads") || !strcmp(key, "checkpoint_every"))) ||
           !strcmp(section, "output");
}

int nf_case_hash(const nf_case *c, uint64_t *out) {
    char *text = NULL;
    size_t size = 0;
    FILE *fp = open_memstream(&text, &size);
    if (!fp) return nf_error(NF_ENOMEM, "case hash: out of memory");
    int rc = nf_case_write_ini_stored(c, fp);
    if (fclose(fp) != 0 && rc >= 0) rc = nf_error(NF_ENOMEM, "case hash: out of memory");
    if (rc < 0) {
        free(text);
        return rc;
    }
    uint64_t h = 14695981039346656037ULL; /* FNV-1a 64 offset basis */
    char section[64] = "";
    for (char *line = text; line && *line;) {
        char *nl = strchr(line, '\n');
        if (nl) *nl = '\0';
        char *p = line;
        while (*p == ' ' || *p == '\t')
            p++;
        if (*p == '[') {
            snprintf(section, sizeof section, "%.*s", (int)strcspn(p + 1, "]"), p + 1);
        } else if (*p && *p != ';' && *p != '#') {
            char key[64];
            snprintf(key, sizeof key, "%.*s", (int)strcspn(p, " ="), p);
            if (!id_excluded(section, key)) {
                const char *parts[3] = {section, ".", p};
                for (int j = 0; j < 3; j++)
                    for (const unsigned char *q = (const unsigned char *)parts[j]; *q;
                         q++)
                        h = (h ^ *q) * 1099511628211ULL; /* FNV prime */
                h = (h ^ '\n') * 1099511628211ULL;
            }
        }
        line = nl ? nl + 1 : NULL;
    }
    free(text);
    *out = h;
    return NF_OK;
}

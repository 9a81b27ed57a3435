/* lammps.c - export of a network state and its strand law to LAMMPS: data
 * file, bond_style table file, minimisation script (lammps.h).
 *
 * Method. Bond types are the distinct (span, weight) pairs of the intact
 * strands (fine strands: one type). Each table samples the law of its type,
 * F(r) = w f(r/m), E(r) = w m u(r/m), at table_points lengths evenly spaced
 * from lo_over_L0 m L0 to hi_over_Lf m L_f; LAMMPS (bond_style table, doc
 * bond_table) wants the force as -dE/dr, so the tension f > 0 of a
 * stretched strand is written as -w f, and the FP line gives the force
 * derivative at both ends, -(w/m) k(r/m), for its splines. The script uses
 * `bond_style table spline N` with N = the file's rows, so LAMMPS does no
 * preliminary re-interpolation. Every file is written to a temporary name in
 * DIR and renamed once all three are complete.
 */
#include "netfrac/lammps.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "netfrac/io.h"
#include "netfrac/status.h"
#include "netfrac/version.h"

#define SAME_REL 1e-12 /* spans/weights equal to this are one bond type */

void nf_lammps_options_default(nf_lammps_options *o) {
    o->table_points = 5000;
    o->lo_over_L0 = 0.05;
    o->hi_over_Lf = 1.5;
    o->affine_start = 0;
    o->U_ref = NAN;
}

static int check_options(const nf_lammps_options *o) {
    if (o->table_points < 10)
        return nf_error(NF_EINVAL, "LAMMPS table: %lld points (expected >= 10)",
                        (long long)o->table_points);
    if (!(o->lo_over_L0 > 0 && o->lo_over_L0 < 1))
        return nf_error(NF_EINVAL, "LAMMPS table: lo_over_L0 = %g (expected in (0, 1))",
                        o->lo_over_L0);
    if (!(o->hi_over_Lf > 1 && isfinite(o->hi_over_Lf)))
        return nf_error(NF_EINVAL, "LAMMPS table: hi_over_Lf = %g (expected > 1)",
                        o->hi_over_Lf);
    return NF_OK;
}

int nf_lammps_bond_types(const nf_network *net, double *span, double *weight,
                         int *n_types, int *type_of) {
    int n = 0;
    for (int64_t s = 0; s < net->n_strands; s++) {
        if (net->broken[s]) {
            type_of[s] = 0;
            continue;
        }
        double m = net->span[s], w = net->weight[s];
        int t = 0;
        while (t < n && !(fabs(span[t] - m) <= SAME_REL * m &&
                          fabs(weight[t] - w) <= SAME_REL * w))
            t++;
        if (t == n) {
            if (n == NF_LAMMPS_MAX_TYPES)
                return nf_error(
                    NF_EINVAL,
                    "LAMMPS export: more than %d distinct strand (span, weight) "
                    "pairs",
                    NF_LAMMPS_MAX_TYPES);
            span[n] = m, weight[n] = w, n++;
        }
        type_of[s] = t + 1;
    }
    *n_types = n;
    return NF_OK;
}

/* Atom type from the node role (lammps.h). */
static int atom_type(uint8_t role) {
    if (role & NF_NODE_BOTTOM) return 2;
    if (role & NF_NODE_TOP) return 3;
    if (role & (NF_NODE_LEFT | NF_NODE_RIGHT)) return 4;
    return 1;
}

/* Position of node i as exported: the state, or the affine stretch of the
 * reference to the state's grip height. */
static void position(const nf_state *st, const nf_lammps_options *o, double ybot,
                     int64_t i, double *px, double *py) {
    const nf_network *net = st->net;
    const int d = net->dim;
    if (o->affine_start) {
        double lam = (st->h - ybot) / (net->h0 - ybot);
        *px = net->X[d * i];
        *py = ybot + (net->X[d * i + 1] - ybot) * lam;
    } else {
        *px = st->x[d * i], *py = st->x[d * i + 1];
    }
}

static double bottom_y(const nf_network *net) {
    double y = INFINITY;
    for (int64_t i = 0; i < net->n_nodes; i++)
        if (net->X[net->dim * i + 1] < y) y = net->X[net->dim * i + 1];
    return isfinite(y) ? y : 0.0;
}

static int64_t count_hanging(const nf_network *net) {
    int64_t n = 0;
    if (!net->master) return 0;
    for (int64_t i = 0; i < net->n_nodes; i++)
        if (net->master[2 * i] >= 0) n++;
    return n;
}

int nf_lammps_write_data(const nf_state *st, const nf_strand *s,
                         const nf_lammps_options *o, const char *title, FILE *fp) {
    const nf_network *net = st->net;
    double span[NF_LAMMPS_MAX_TYPES], weight[NF_LAMMPS_MAX_TYPES];
    int nt = 0;
    NF_TRY(check_options(o));
    if (net->dim != 2)
        return nf_error(NF_EINVAL, "LAMMPS export: dimension %d (2D only)", net->dim);
    int *type_of =
        malloc((size_t)(net->n_strands > 0 ? net->n_strands : 1) * sizeof *type_of);
    if (!type_of) return nf_error(NF_ENOMEM, "LAMMPS export: out of memory");
    int rc = nf_lammps_bond_types(net, span, weight, &nt, type_of);
    if (rc < 0) {
        free(type_of);
        return rc;
    }
    int64_t nb = 0;
    for (int64_t k = 0; k < net->n_strands; k++)
        if (type_of[k]) nb++;
    double ybot = bottom_y(net);
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (int64_t i = 0; i < net->n_nodes; i++) {
        double p[2];
        position(st, o, ybot, i, &p[0], &p[1]);
        for (int a = 0; a < 2; a++)
            lo[a] = fmin(lo[a], p[a]), hi[a] = fmax(hi[a], p[a]);
    }
    nf_strand_info in;
    nf_strand_get_info(s, &in);
    double pad = fmax(in.L_f, 0.05 * fmax(hi[0] - lo[0], hi[1] - lo[1]));
    fprintf(fp, "LAMMPS data file: netfrac %s, %s, h = %.17g (h/h0 = %.10g)\n\n",
            NF_VERSION, title ? title : "network", st->h, st->h / net->h0);
    fprintf(fp, "%lld atoms\n4 atom types\n%lld bonds\n%d bond types\n\n",
            (long long)net->n_nodes, (long long)nb, nt > 0 ? nt : 1);
    fprintf(fp, "%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n-0.5 0.5 zlo zhi\n\n",
            lo[0] - pad, hi[0] + pad, lo[1] - pad, hi[1] + pad);
    fprintf(fp, "Masses\n\n1 1\n2 1\n3 1\n4 1\n\n");
    fprintf(fp, "Atoms # bond\n\n");
    for (int64_t i = 0; i < net->n_nodes; i++) {
        double px, py;
        position(st, o, ybot, i, &px, &py);
        fprintf(fp, "%lld 1 %d %.17g %.17g 0\n", (long long)i + 1,
                atom_type(net->role[i]), px, py);
    }
    if (nb > 0) {
        fprintf(fp, "\nBonds\n\n");
        int64_t id = 1;
        for (int64_t k = 0; k < net->n_strands; k++)
            if (type_of[k])
                fprintf(fp, "%lld %d %lld %lld\n", (long long)id++, type_of[k],
                        (long long)net->ends[2 * k] + 1,
                        (long long)net->ends[2 * k + 1] + 1);
    }
    free(type_of);
    if (ferror(fp))
        return nf_error(NF_EIO, "writing the LAMMPS data file: %s", strerror(errno));
    return NF_OK;
}

/* The bond types of net (span and weight of each), without the type of each
 * strand; a network without strands still gets one type, m = w = 1 (a table
 * for an empty network). */
static int bond_types(const nf_network *net, double *span, double *weight, int *nt) {
    int *type_of =
        malloc((size_t)(net->n_strands > 0 ? net->n_strands : 1) * sizeof *type_of);
    if (!type_of) return nf_error(NF_ENOMEM, "LAMMPS export: out of memory");
    int rc = nf_lammps_bond_types(net, span, weight, nt, type_of);
    free(type_of);
    NF_TRY(rc);
    if (*nt == 0) span[0] = weight[0] = 1.0, *nt = 1;
    return NF_OK;
}

int nf_lammps_write_table(const nf_network *net, const nf_strand *s,
                          const nf_lammps_options *o, FILE *fp) {
    double span[NF_LAMMPS_MAX_TYPES], weight[NF_LAMMPS_MAX_TYPES];
    int nt = 0;
    NF_TRY(check_options(o));
    NF_TRY(bond_types(net, span, weight, &nt));
    nf_strand_info in;
    nf_strand_get_info(s, &in);
    const int64_t n = o->table_points;
    fprintf(fp, "# netfrac %s: the strand law as LAMMPS bond tables (bond_style table)\n",
            NF_VERSION);
    fprintf(fp, "# law %s, reference %s, f_f = %.17g, L_f = %.17g, L0 = %.17g\n",
            nf_case_law_name(in.law),
            in.reference == NF_REF_STRESS_FREE ? "stress-free" : "prestressed", in.f_f,
            in.L_f, in.L0);
    fprintf(fp, "# columns: index, r, E(r) = w m u(r/m), F(r) = -dE/dr = -w f(r/m)\n");
    for (int t = 0; t < nt; t++) {
        double m = span[t], w = weight[t];
        double r_lo = o->lo_over_L0 * m * in.L0, r_hi = o->hi_over_Lf * m * in.L_f;
        double k_lo, k_hi;
        nf_strand_eval(s, r_lo / m, NULL, &k_lo, NULL);
        nf_strand_eval(s, r_hi / m, NULL, &k_hi, NULL);
        fprintf(fp, "\n# span m = %.17g, weight w = %.17g\nSTRAND_%d\n", m, w, t + 1);
        fprintf(fp, "N %lld FP %.17g %.17g\n\n", (long long)n, -(w / m) * k_lo,
                -(w / m) * k_hi);
        for (int64_t i = 0; i < n; i++) {
            double r =
                i == n - 1 ? r_hi : r_lo + (r_hi - r_lo) * (double)i / (double)(n - 1);
            double f = 0, u = 0;
            nf_strand_eval(s, r / m, &f, NULL, &u);
            fprintf(fp, "%lld %.17g %.17g %.17g\n", (long long)i + 1, r, w * m * u,
                    -w * f);
        }
    }
    if (ferror(fp))
        return nf_error(NF_EIO, "writing the LAMMPS table: %s", strerror(errno));
    return NF_OK;
}

int nf_lammps_write_input(const nf_state *st, const nf_strand *s,
                          const nf_lammps_options *o, const char *data_name,
                          const char *table_name, FILE *fp) {
    const nf_network *net = st->net;
    double span[NF_LAMMPS_MAX_TYPES], weight[NF_LAMMPS_MAX_TYPES];
    int nt = 0;
    NF_TRY(check_options(o));
    NF_TRY(bond_types(net, span, weight, &nt));
    double mmax = 1.0;
    for (int t = 0; t < nt; t++)
        mmax = fmax(mmax, span[t]);
    nf_strand_info in;
    nf_strand_get_info(s, &in);
    int64_t hanging = count_hanging(net);
    fprintf(fp,
            "# in.minimize - netfrac %s: minimise the exported network with the grips\n"
            "# held (bottom clamped, top clamped at h = %.17g, h/h0 = %.10g; sides\n"
            "# fixed in x). Run: lmp -in in.minimize\n",
            NF_VERSION, st->h, st->h / net->h0);
    fprintf(fp, "# Start: %s.\n",
            o->affine_start ? "the affine stretch of the reference to h"
                            : "netfrac's equilibrium at h");
    if (hanging > 0)
        fprintf(fp,
                "# NOTE: %lld hanging nodes of the coarse-graining transitions are free "
                "atoms\n# here (LAMMPS cannot tie them to their masters' midpoint): the "
                "energy\n# may come out lower than netfrac's.\n",
                (long long)hanging);
    fprintf(fp, "\nunits lj\ndimension 2\nboundary s s p\natom_style bond\n"
                "atom_modify map array sort 0 0.0\n");
    /* no pair style: ghost atoms need a cutoff of the longest bond */
    fprintf(fp, "comm_modify cutoff %.17g\n", 2.0 * o->hi_over_Lf * mmax * in.L_f);
    fprintf(fp, "read_data %s\n", data_name);
    fprintf(fp, "bond_style table spline %lld\n", (long long)o->table_points);
    for (int t = 0; t < nt; t++)
        fprintf(fp, "bond_coeff %d %s STRAND_%d\n", t + 1, table_name, t + 1);
    fprintf(fp, "\ngroup bottom type 2\ngroup top type 3\ngroup sides type 4\n"
                "fix hold_bottom bottom setforce 0.0 0.0 0.0\n"
                "fix hold_top top setforce 0.0 0.0 0.0\n"
                "fix hold_sides sides setforce 0.0 NULL 0.0\n"
                "fix plane all enforce2d\n"
                "neigh_modify every 1 delay 0 check yes\n\n"
                "thermo_style custom step pe fnorm\n"
                "thermo_modify norm no format float %%.15g\nthermo 1000\n"
                "min_style cg\n");
    fprintf(fp, "minimize 0.0 %.6g 200000 2000000\n", 1e-9 * in.f_f);
    fprintf(fp, "\nvariable E equal pe\n");
    if (isfinite(o->U_ref)) fprintf(fp, "print \"netfrac_energy %.15g\"\n", o->U_ref);
    fprintf(fp, "print \"lammps_energy $(v_E:%%.15g)\"\n");
    if (ferror(fp))
        return nf_error(NF_EIO, "writing the LAMMPS input: %s", strerror(errno));
    return NF_OK;
}

double nf_lammps_state_energy(const nf_state *st, const nf_strand *s) {
    const nf_network *net = st->net;
    const int d = net->dim;
    double U = 0.0;
    for (int64_t k = 0; k < net->n_strands; k++) {
        if (net->broken[k]) continue;
        const double *a = st->x + d * net->ends[2 * k],
                     *b = st->x + d * net->ends[2 * k + 1];
        double L2 = 0.0;
        for (int p = 0; p < d; p++)
            L2 += (b[p] - a[p]) * (b[p] - a[p]);
        double m = net->span[k], w = net->weight[k], u = 0.0;
        nf_strand_eval(s, sqrt(L2) / m, NULL, NULL, &u);
        U += w * m * u;
    }
    return U;
}

/* One file of the export to a temporary in dir. */
static int write_temp(const char *dir, const char *name, char *tmp, size_t size,
                      int (*write)(FILE *, const void *), const void *ctx) {
    if (snprintf(tmp, size, "%s/.%s.XXXXXX", dir, name) >= (int)size)
        return nf_error(NF_EIO, "output path '%s/%s' too long", dir, name);
    int fd = mkstemp(tmp);
    if (fd < 0) {
        int e = errno;
        tmp[0] = '\0';
        return nf_error(NF_EIO, "cannot create '%s/%s': %s", dir, name, strerror(e));
    }
    fchmod(fd, 0644);
    FILE *fp = fdopen(fd, "w");
    if (!fp) {
        close(fd);
        return nf_error(NF_EIO, "cannot write '%s/%s': %s", dir, name, strerror(errno));
    }
    int rc = write(fp, ctx);
    if (fclose(fp) != 0 && rc >= 0)
        rc = nf_error(NF_EIO, "cannot write '%s/%s': %s", dir, name, strerror(errno));
    return rc;
}

typedef struct export_ctx {
    const nf_state *st;
    const nf_strand *s;
    const nf_lammps_options *o;
    const char *title;
} export_ctx;

static int w_data(FILE *fp, const void *c) {
    const export_ctx *x = c;
    return nf_lammps_write_data(x->st, x->s, x->o, x->title, fp);
}
static int w_table(FILE *fp, const void *c) {
    const export_ctx *x = c;
    return nf_lammps_write_table(x->st->net, x->s, x->o, fp);
}
static int w_input(FILE *fp, const void *c) {
    const export_ctx *x = c;
    return nf_lammps_write_input(x->st, x->s, x->o, "network.data", "strand.table", fp);
}

static int export_files(const char *dir, const nf_state *st, const nf_strand *s,
                        const nf_lammps_options *o, const char *title) {
    static const char *const names[3] = {"network.data", "strand.table", "in.minimize"};
    int (*const writers[3])(FILE *, const void *) = {w_data, w_table, w_input};
    char tmp[3][NF_PATH_MAX], final[3][NF_PATH_MAX];
    int renamed[3] = {0, 0, 0}, rc;
    export_ctx ctx = {st, s, o, title};
    if (!st || !st->net || !st->x)
        return nf_error(NF_EINVAL, "LAMMPS export: no network state");
    NF_TRY(nf_io_mkdir_p(dir));
    for (int i = 0; i < 3; i++)
        tmp[i][0] = '\0';
    for (int i = 0; i < 3; i++) {
        rc = write_temp(dir, names[i], tmp[i], sizeof tmp[i], writers[i], &ctx);
        if (rc < 0) goto fail;
    }
    for (int i = 0; i < 3; i++) {
        snprintf(final[i], sizeof final[i], "%s/%s", dir, names[i]);
        if (rename(tmp[i], final[i]) != 0) {
            rc = nf_error(NF_EIO, "cannot rename '%s' to '%s': %s", tmp[i], final[i],
                          strerror(errno));
            goto fail;
        }
        tmp[i][0] = '\0', renamed[i] = 1;
    }
    return NF_OK;
fail:
    for (int i = 0; i < 3; i++) {
        if (tmp[i][0]) unlink(tmp[i]);
        if (renamed[i]) unlink(final[i]);
    }
    return rc;
}

static int write_set(const char *stage, void *ctx) {
    const export_ctx *x = ctx;
    return export_files(stage, x->st, x->s, x->o, x->title);
}

/* The three files as one output set of command export-lammps (io.h). */
int nf_lammps_export(const char *dir, const nf_state *st, const nf_strand *s,
                     const nf_lammps_options *o, const char *title) {
    if (!st || !st->net || !st->x)
        return nf_error(NF_EINVAL, "LAMMPS export: no network state");
    NF_TRY(check_options(o)); /* before the folder is claimed */
    export_ctx x = {st, s, o, title};
    return nf_io_write_set(dir, "export-lammps", "in.minimize", write_set, &x);
}

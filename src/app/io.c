/* io.c - result files: results.json, case.ini, the load curves, the VTK
 * state, the strand table (io.h). They are written through an output set
 * (outset.c) and each file through atomic_file.h.
 */
#include "netfrac/io.h"

#include <cjson/cJSON.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "base/fault.h"
#include "netfrac/atomic_file.h"
#include "netfrac/results.h"
#include "netfrac/status.h"
#include "netfrac/version.h"

int nf_io_mkdir_p(const char *dir) {
    char buf[NF_PATH_MAX];
    struct stat st;
    size_t n = strlen(dir);
    if (n == 0) return nf_error(NF_EINVAL, "output directory: empty path");
    if (n >= sizeof buf)
        return nf_error(NF_EINVAL, "output directory '%s': path too long", dir);
    memcpy(buf, dir, n + 1);
    for (char *p = buf + 1; *p; p++) {
        if (*p != '/') continue;
        *p = '\0';
        if (mkdir(buf, 0777) != 0 && errno != EEXIST)
            return nf_error(NF_EIO, "cannot create directory '%s': %s", buf,
                            strerror(errno));
        *p = '/';
    }
    if (mkdir(buf, 0777) != 0 && errno != EEXIST)
        return nf_error(NF_EIO, "cannot create directory '%s': %s", buf, strerror(errno));
    if (stat(buf, &st) != 0 || !S_ISDIR(st.st_mode))
        return nf_error(NF_EIO, "output directory '%s' exists and is not a directory",
                        buf);
    return NF_OK;
}

/* ---- results.json ------------------------------------------------------------ */

/* JSON add helpers (io.h): a NULL object or a failed add sets *oom. */
void nf_io_json_num(void *obj, const char *name, double v, int *oom) {
    cJSON *o = obj;
    if (!(isfinite(v) ? cJSON_AddNumberToObject(o, name, v)
                      : cJSON_AddNullToObject(o, name)))
        *oom = 1;
}
void nf_io_json_int(void *obj, const char *name, int64_t v, int *oom) {
    if (!cJSON_AddNumberToObject((cJSON *)obj, name, (double)v))
        *oom = 1; /* exact below 2^53 */
}
void nf_io_json_str(void *obj, const char *name, const char *v, int *oom) {
    if (!cJSON_AddStringToObject((cJSON *)obj, name, v)) *oom = 1;
}

void *nf_io_json_document(const char *command, const nf_case *c, int *oom) {
    cJSON *root = cJSON_CreateObject();
    if (!root) return NULL;
    nf_io_json_str(root, "netfrac", NF_VERSION, oom);
    if (command) nf_io_json_str(root, "command", command, oom);
    cJSON *cj = nf_case_to_json(c);
    if (!cj || !cJSON_AddItemToObject(root, "case", cj)) {
        cJSON_Delete(cj);
        cJSON_Delete(root);
        return NULL;
    }
    return root;
}

/* The whole results document; NULL on out of memory. */
static cJSON *results_json(const nf_case *c, const nf_strand *s,
                           const nf_puretest_result *r) {
    int oom = 0;
    cJSON *root = nf_io_json_document(NULL, c, &oom);
    if (!root) return NULL;
    int reference = c->strand.reference;
    if (s) {
        nf_strand_info in;
        nf_strand_get_info(s, &in);
        reference = in.reference;
        nf_io_json_derived(root, s, &oom);
    } else if (!cJSON_AddNullToObject(root, nf_derived_block.key)) {
        oom = 1;
    }
    cJSON *o = cJSON_AddObjectToObject(root, NF_RESULTS_BLOCK);
    if (!o) oom = 1;
    nf_results_add_all(o, c, r, &oom);
    nf_io_json_str(root, "reference_state", nf_case_reference_name(reference), &oom);
    if (oom) {
        cJSON_Delete(root);
        return NULL;
    }
    return root;
}

/* "derived": every derived quantity of the strand law (io.h). */
void nf_io_json_derived(void *root, const nf_strand *s, int *oom) {
    nf_strand_info in;
    nf_strand_get_info(s, &in);
    nf_field_writer w = nf_fields_open(root, &nf_derived_block, oom);
    nf_fields_str(&w, NF_DERIVED_LAW, nf_case_law_name(in.law));
    nf_fields_str(&w, NF_DERIVED_REFERENCE, nf_case_reference_name(in.reference));
    nf_fields_num(&w, NF_DERIVED_F_F, in.f_f);
    nf_fields_num(&w, NF_DERIVED_L_F, in.L_f);
    nf_fields_num(&w, NF_DERIVED_L0, in.L0);
    nf_fields_num(&w, NF_DERIVED_K1, in.K1);
    nf_fields_num(&w, NF_DERIVED_K2, in.K2);
    nf_fields_num(&w, NF_DERIVED_LX, in.Lx);
    nf_fields_num(&w, NF_DERIVED_K_LIN, in.k_lin);
    nf_fields_num(&w, NF_DERIVED_K0, in.k0);
    nf_fields_num(&w, NF_DERIVED_F_L0, in.f_L0);
    nf_fields_num(&w, NF_DERIVED_U_STRAND, in.U_strand);
    nf_fields_int(&w, NF_DERIVED_TABLE_POINTS, in.table_points);
}

/* ---- the run ---------------------------------------------------------------- */

/* ---- VTK ------------------------------------------------------------------- */

int nf_io_write_vtu(const nf_state *st, const nf_strand *law, FILE *fp) {
    const nf_network *net = st->net;
    const int d = net->dim;
    nf_strand_info in;
    nf_strand_get_info(law, &in);
    fprintf(fp,
            "<?xml version=\"1.0\"?>\n"
            "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
            "byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n"
            "<FieldData><DataArray type=\"Float64\" Name=\"h\" "
            "NumberOfTuples=\"1\" format=\"ascii\">%.17g</DataArray></FieldData>\n"
            "<Piece NumberOfPoints=\"%lld\" NumberOfCells=\"%lld\">\n",
            st->h, (long long)net->n_nodes, (long long)net->n_strands);
    fprintf(fp, "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" "
                "format=\"ascii\">\n");
    for (int64_t i = 0; i < net->n_nodes; i++)
        fprintf(fp, "%.12g %.12g %.12g\n", st->x[d * i], st->x[d * i + 1],
                d == 3 ? st->x[d * i + 2] : 0.0);
    fprintf(fp, "</DataArray></Points>\n<Cells>\n"
                "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
    for (int64_t k = 0; k < net->n_strands; k++)
        fprintf(fp, "%lld %lld\n", (long long)net->ends[2 * k],
                (long long)net->ends[2 * k + 1]);
    fprintf(fp, "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" "
                "format=\"ascii\">\n");
    for (int64_t k = 0; k < net->n_strands; k++)
        fprintf(fp, "%lld\n", (long long)(2 * k + 2));
    fprintf(fp, "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" "
                "format=\"ascii\">\n");
    for (int64_t k = 0; k < net->n_strands; k++)
        fputs("3\n", fp); /* VTK_LINE */
    fprintf(fp, "</DataArray>\n</Cells>\n<CellData Scalars=\"energy\">\n");
    static const char *const field[3] = {"force", "stretch", "energy"};
    for (int q = 0; q < 3; q++) {
        fprintf(fp, "<DataArray type=\"Float64\" Name=\"%s\" format=\"ascii\">\n",
                field[q]);
        for (int64_t k = 0; k < net->n_strands; k++) {
            double vec[3];
            double L = nf_network_strand_vector(net, st->x, k, vec); /* offset included */
            double m = net->span[k], w = net->weight[k], f = 0.0, u = 0.0;
            if (!net->broken[k]) nf_strand_eval(law, L / m, &f, NULL, &u);
            double v = q == 0   ? w * f
                       : q == 1 ? L / (m * in.L_f)
                                : w * m * u; /* F = w f(L/m) */
            fprintf(fp, "%.9g\n", v);
        }
        fprintf(fp, "</DataArray>\n");
    }
    fprintf(fp, "<DataArray type=\"UInt8\" Name=\"broken\" format=\"ascii\">\n");
    for (int64_t k = 0; k < net->n_strands; k++)
        fprintf(fp, "%d\n", net->broken[k] ? 1 : 0);
    fprintf(fp, "</DataArray>\n<DataArray type=\"Int32\" Name=\"level\" "
                "format=\"ascii\">\n");
    for (int64_t k = 0; k < net->n_strands; k++)
        fprintf(fp, "%d\n", (int)net->level[k]);
    fprintf(fp, "</DataArray>\n</CellData>\n<PointData Vectors=\"displacement\">\n"
                "<DataArray type=\"Float64\" Name=\"displacement\" "
                "NumberOfComponents=\"3\" format=\"ascii\">\n");
    for (int64_t i = 0; i < net->n_nodes; i++)
        fprintf(fp, "%.12g %.12g %.12g\n", st->x[d * i] - net->X[d * i],
                st->x[d * i + 1] - net->X[d * i + 1],
                d == 3 ? st->x[d * i + 2] - net->X[d * i + 2] : 0.0);
    fprintf(fp,
            "</DataArray>\n</PointData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
    if (ferror(fp)) return nf_error(NF_EIO, "writing the VTU file: %s", strerror(errno));
    return NF_OK;
}

enum { F_CASE, F_NOTCHED, F_UNNOTCHED, F_VTU, F_RESULTS, F_COUNT };

int nf_io_write_run_files(const char *dir, const nf_case *c, const nf_strand *s,
                          const nf_puretest_result *r, const nf_curve *notched,
                          const nf_curve *unnotched, const nf_state *critical) {
    static const char *const names[F_COUNT] = {"case.ini", "notched.csv", "unnotched.csv",
                                               "critical.vtu", "results.json"};
    nf_atomic_file *f = calloc(F_COUNT, sizeof *f);
    const nf_curve *curve[F_COUNT] = {NULL, notched, unnotched, NULL};
    char *text = NULL;
    cJSON *root = NULL;
    FILE *fp = NULL;
    int rc;
    if (!f) return nf_error(NF_ENOMEM, "writing results: out of memory");
    rc = nf_io_mkdir_p(dir);
    if (rc < 0) goto done;
    root = results_json(c, s, r);
    text = root ? cJSON_Print(root) : NULL;
    if (!text) {
        rc = nf_error(NF_ENOMEM, "writing results.json: out of memory");
        goto done;
    }
    for (int i = 0; i < F_COUNT; i++) {
        if ((i == F_NOTCHED || i == F_UNNOTCHED) && !curve[i]) continue;
        if (i == F_VTU && !(critical && critical->net)) continue;
        rc = nf_atomic_open(dir, names[i], &f[i], &fp);
        if (rc < 0) goto done;
        if (i == F_CASE) {
            rc = nf_case_write_ini(c, fp);
        } else if (i == F_VTU) {
            rc = nf_io_write_vtu(critical, s, fp);
        } else if (i == F_RESULTS) {
            fputs(text, fp);
            fputc('\n', fp);
        } else if (i == F_NOTCHED) {
            fprintf(fp, "h,force,stretch_max\n");
            for (int64_t j = 0; j < notched->n; j++)
                fprintf(fp, "%.17g,%.17g,%.17g\n", notched->h[j], notched->force[j],
                        notched->stretch_max[j]);
        } else {
            fprintf(fp, "h,s\n");
            for (int64_t j = 0; j < unnotched->n; j++)
                fprintf(fp, "%.17g,%.17g\n", unnotched->h[j], unnotched->s[j]);
        }
        int rc2 = nf_atomic_close(&f[i], fp);
        fp = NULL;
        if (rc < 0) rc = nf_error(NF_EIO, "cannot write '%s'", f[i].final);
        if (rc2 < 0) rc = rc2;
        if (rc < 0) goto done;
    }
    for (int i = 0; i < F_COUNT; i++) { /* results.json is last */
        if (!f[i].tmp[0]) continue;
        rc = nf_atomic_commit(&f[i]);
        if (rc < 0) goto done;
    }
done:
    if (rc < 0) {
        for (int i = 0; i < F_COUNT; i++) {
            if (f[i].tmp[0]) unlink(f[i].tmp);
            if (f[i].renamed) unlink(f[i].final);
        }
    }
    free(f);
    cJSON_free(text);
    cJSON_Delete(root);
    return rc;
}

typedef struct run_files {
    const nf_case *c;
    const nf_strand *s;
    const nf_puretest_result *r;
    const nf_curve *notched, *unnotched;
    const nf_state *critical;
} run_files;

static int write_run_files(const char *stage, void *ctx) {
    const run_files *x = ctx;
    return nf_io_write_run_files(stage, x->c, x->s, x->r, x->notched, x->unnotched,
                                 x->critical);
}

int nf_io_write_run(const char *dir, const nf_case *c, const nf_strand *s,
                    const nf_puretest_result *r, const nf_curve *notched,
                    const nf_curve *unnotched, const nf_state *critical) {
    run_files x = {c, s, r, notched, unnotched, critical};
    return nf_io_write_set(dir, "run", "results.json", write_run_files, &x);
}

/* ---- the strand table ----------------------------------------------------------- */

/* Prestressed tables start just above L = 0, where the law is singular. */
#define NF_IO_PRESTRESSED_L_START 1e-6 /* times L_f */

int nf_io_write_strand_csv(const nf_strand *s, int64_t n, FILE *fp) {
    nf_strand_info in;
    if (n < 2)
        return nf_error(NF_EINVAL,
                        "strand table: points = %lld (expected an integer >= 2)",
                        (long long)n);
    nf_strand_get_info(s, &in);
    double L_start =
        in.reference == NF_REF_STRESS_FREE ? in.L0 : NF_IO_PRESTRESSED_L_START * in.L_f;
    fprintf(fp, "L,f,k,u\n");
    for (int64_t i = 0; i < n; i++) {
        double L = i == n - 1
                       ? in.L_f
                       : L_start + (in.L_f - L_start) * (double)i / (double)(n - 1);
        double f = NAN, k = NAN, u = NAN;
        nf_strand_eval(s, L, &f, &k, &u);
        fprintf(fp, "%.17g,%.17g,%.17g,%.17g\n", L, f, k, u);
    }
    if (fflush(fp) != 0 || ferror(fp))
        return nf_error(NF_EIO, "writing the strand table: %s", strerror(errno));
    return NF_OK;
}

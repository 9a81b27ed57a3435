/* lab.c - what the commands for lab data share (lab.h). */
#include "lab.h"

#include <stdio.h>
#include <unistd.h>

#include "netfrac/lattice.h"
#include "netfrac/status.h"

int lab_load_case(const char *path, const cli_args *a, nf_case *c) {
    NF_TRY(load_case(path, a, c));
    if (!nf_lattice_about_z(&c->lattice)) /* the cell and alpha table are about z */
        return nf_error(NF_EINVAL,
                        "network.crack_plane = '%d %d %d', network.crack_front = '%d %d "
                        "%d': the lab commands take the default orientation (0 1 0), "
                        "[0 0 1] and network.angle; a tilted lattice: netfrac run",
                        c->lattice.plane[0], c->lattice.plane[1], c->lattice.plane[2],
                        c->lattice.front[0], c->lattice.front[1], c->lattice.front[2]);
    return NF_OK;
}

int out_begin(outset *o, const char *out, const char *command) {
    NF_TRY(nf_io_set_claim(&o->set, out, command));
    int rc = nf_io_set_stage(&o->set);
    if (rc < 0) {
        nf_io_set_end(&o->set, 1);
        return rc;
    }
    o->dir = o->set.stage;
    return NF_OK;
}

int out_open(outset *o, const char *name, FILE **fp) {
    if (o->n >= LAB_MAX_FILES) return nf_error(NF_EINTERNAL, "too many output files");
    NF_TRY(nf_atomic_open(o->dir, name, &o->t[o->n], fp));
    o->n++;
    return NF_OK;
}

int out_json(outset *o, const char *name, cJSON *root) {
    char *text = root ? cJSON_Print(root) : NULL;
    if (!text) return nf_error(NF_ENOMEM, "writing %s: out of memory", name);
    FILE *fp;
    int rc = out_open(o, name, &fp);
    if (rc == NF_OK) {
        fprintf(fp, "%s\n", text);
        rc = nf_atomic_close(&o->t[o->n - 1], fp);
    }
    cJSON_free(text);
    return rc;
}

int out_commit(outset *o, const char *main_file) {
    int rc = NF_OK;
    for (int i = 0; i < o->n && rc >= 0; i++)
        rc = nf_atomic_commit(&o->t[i]);
    if (rc >= 0) rc = nf_io_set_commit(&o->set, main_file);
    o->n = 0, o->plot[0] = '\0'; /* in the set, or gone with the staging folder */
    int rc2 = nf_io_set_end(&o->set, 1);
    return rc < 0 ? rc : rc2;
}

void out_discard(outset *o) {
    for (int j = 0; j < o->n; j++)
        nf_atomic_discard(&o->t[j]);
    o->n = 0;
    if (o->plot[0]) { /* the plot renames its own files: remove them */
        char p[NF_PATH_MAX + 8];
        snprintf(p, sizeof p, "%s.png", o->plot);
        unlink(p);
        snprintf(p, sizeof p, "%s.svg", o->plot);
        unlink(p);
        o->plot[0] = '\0';
    }
    nf_io_set_end(&o->set, 1); /* the staging folder goes */
}

int lab_fail(lab_run *l, int rc) {
    out_discard(&l->o);
    return fail(rc);
}

int lab_close(lab_run *l, int code) {
    code = end_out(&l->out, code);
    cJSON_Delete(l->root);
    cli_args_free(&l->a);
    return code;
}

int fitted_case(const nf_case *c, double K1, double K2, double Lx, double L0, double f_f,
                nf_case *out) {
    char kv[128];
    *out = *c;
    NF_TRY(nf_case_set(out, "strand.law=mfjc"));
    NF_TRY(nf_case_set(out, "strand.table="));
    const char *names[] = {"K1", "K2", "Lx", "L0", "f_f"};
    const double vals[] = {K1, K2, Lx, L0, f_f};
    for (int i = 0; i < 5; i++) {
        snprintf(kv, sizeof kv, "strand.%s=%.17g", names[i], vals[i]);
        NF_TRY(nf_case_set(out, kv));
    }
    return NF_OK;
}

int write_case_ini(outset *o, const nf_case *c) {
    FILE *fp;
    NF_TRY(out_open(o, "case.ini", &fp));
    int rc = nf_case_write_ini(c, fp);
    int rc2 = nf_atomic_close(&o->t[o->n - 1], fp);
    return rc < 0 ? rc : rc2;
}

int no_convergence(const char *cmd, const nf_lsq_result *lsq) {
    fprintf(stderr,
            "netfrac: %s: the least-squares fit did not converge (%s after %lld "
            "iterations); nothing written\n",
            cmd, lsq->reason == NF_LSQ_MAX_ITER ? "iteration limit" : "no progress",
            (long long)lsq->iterations);
    return EXIT_NO_ANSWER;
}

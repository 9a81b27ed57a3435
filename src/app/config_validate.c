/* config_validate.c - the checks across keys of a case (nf_case_validate,
 * config.h): the 3D keys of a 2D lattice, the validated coarse layouts, the
 * [strand] keys each law takes and the forms that exclude each other, the
 * step ranges, the orientation, and every per-key check again for values set
 * directly in C. Failure: NF_EINVAL naming the keys and what is allowed.
 */
#include "app/config_keys.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "netfrac/measured.h"
#include "netfrac/status.h"

static int check_2d_keys(const nf_case *c) {
    /* the 3D keys of a 2D lattice: only their defaults (which a 2D sample is:
     * unit thickness, no z faces), as old echoes and examples/default.ini give */
    if (nf_lattice_dim(c->lattice.kind) == 2) {
        const char *lat = nf_lattice_name(c->lattice.kind);
        if (nf__case_is_given_at(c, nf__case_find_key("network", "thickness")) &&
            c->lattice.thickness != 1)
            return nf_error(
                NF_EINVAL,
                "network.thickness = '%lld': only a 3D lattice (simple_cubic, "
                "bcc, diamond) has a thickness; network.lattice = %s is 2D "
                "(remove the key, or leave it at 1)",
                (long long)c->lattice.thickness, lat);
        if (nf__case_is_given_at(c, nf__case_find_key("network", "z_faces")) &&
            c->lattice.z_faces != NF_Z_PERIODIC)
            return nf_error(
                NF_EINVAL,
                "network.z_faces = '%s': only a 3D lattice (simple_cubic, bcc, "
                "diamond) has z faces; network.lattice = %s is 2D (remove the "
                "key, or leave it periodic)",
                nf__case_z_faces_names[c->lattice.z_faces], lat);
    }
    return NF_OK;
}

static int check_coarse_layout(const nf_case *c) {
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
    return NF_OK;
}

/* "strand.K1, strand.K2 and strand.Lx" (all = 1) or "strand.K1, K2, Lx". */
static void key_list(const char *const *keys, int all, char *buf, size_t n) {
    size_t used = 0;
    buf[0] = '\0';
    for (int j = 0; keys[j] && used < n; j++)
        used += (size_t)snprintf(buf + used, n - used, "%s%s%s",
                                 !j                    ? ""
                                 : !all || keys[j + 1] ? ", "
                                                       : " and ",
                                 !j || all ? "strand." : "", keys[j]);
}

/* The [strand] keys given that law does not take (all in one message: one
 * edit fixes the file), and the forms of a law that exclude each other (the
 * table of the laws, law/law.h). */
static int check_law_keys(const nf_case *c, const nf_strand_params *p) {
    const nf__law *law = nf__law_of((int)p->law);
    char unused[768];
    size_t used = 0;
    unused[0] = '\0';
    for (int i = 0; i < nf__case_nkeys; i++) { /* all at once: one edit fixes the file */
        if (strcmp(nf__case_keys[i].section, "strand") || !nf__case_is_given_at(c, i))
            continue;
        if (nf__law_takes(p->law, nf__case_keys[i].key)) continue;
        char v[NF_PATH_MAX];
        if (used < sizeof unused)
            used += (size_t)snprintf(unused + used, sizeof unused - used,
                                     "%sstrand.%s = '%s'", used ? ", " : "",
                                     nf__case_keys[i].key,
                                     nf__case_value_text(c, i, v, sizeof v));
    }
    if (used)
        return nf_error(
            NF_EINVAL,
            "strand.law = %s does not use %s (remove or comment out, or change "
            "the law)",
            law->name, unused);
    const nf__law_form *form = law->form;
    if (form) {
        int given = 0, all = 0;
        const char *missing = NULL;
        for (all = 0; form->keys[all]; all++) {
            if (nf__case_given_strand(c, form->keys[all]))
                given++;
            else if (!missing)
                missing = form->keys[all];
        }
        char keys[256];
        if (given > 0 && given < all) {
            key_list(form->keys, 1, keys, sizeof keys);
            return nf_error(NF_EINVAL, "%s go together: missing strand.%s", keys,
                            missing);
        }
        if (given == all) {
            for (int j = 0; form->replaces[j]; j++) {
                if (!nf__case_given_strand(c, form->replaces[j])) continue;
                char v[64];
                nf__case_value_text(c, nf__case_find_key("strand", form->replaces[j]), v,
                                    sizeof v);
                key_list(form->keys, 0, keys, sizeof keys);
                return nf_error(NF_EINVAL, "strand.%s = '%s' given together with %s: %s",
                                form->replaces[j], v, keys, form->either);
            }
        }
    }
    return NF_OK;
}

static int check_strand_forms(const nf_strand_params *p) {
    char a[64], b[64];
    if (!isnan(p->stretch_f) && !isnan(p->L0)) {
        nf__case_fmt_double(p->stretch_f, a, sizeof a);
        nf__case_fmt_double(p->L0, b, sizeof b);
        return nf_error(NF_EINVAL,
                        "strand.stretch_f = '%s' and strand.L0 = '%s' both given: give "
                        "one (L0 = L_f / stretch_f)",
                        a, b);
    }
    if (nf__law_takes(p->law, "table")) {
        if (!p->table)
            return nf_error(NF_EINVAL,
                            "strand.table: required when strand.law = %s "
                            "(a CSV file of length,force rows)",
                            nf_case_law_name(p->law));
        /* a regular file within the reader's size limit, checked before reading */
        NF_TRY(nf_measured_check_file(p->table, "strand.table"));
    }
    return NF_OK;
}

/* The ranges between keys: dh_min <= dh_initial <= dh_max, decay steps. */
static int check_steps(const nf_case *c) {
    char a[64], b[64], d[64];
    const nf_solver_params *s = &c->solver;
    if (!(s->dh_min <= s->dh_initial && s->dh_initial <= s->dh_max)) {
        nf__case_fmt_double(s->dh_initial, a, sizeof a);
        nf__case_fmt_double(s->dh_min, b, sizeof b);
        nf__case_fmt_double(s->dh_max, d, sizeof d);
        return nf_error(NF_EINVAL,
                        "solver.dh_initial = '%s': must lie in [solver.dh_min, "
                        "solver.dh_max] = [%s, %s]",
                        a, b, d);
    }
    if (!(c->decay.step_min <= c->decay.step_max)) {
        nf__case_fmt_double(c->decay.step_min, a, sizeof a);
        nf__case_fmt_double(c->decay.step_max, b, sizeof b);
        return nf_error(NF_EINVAL,
                        "decay.step_min = '%s': must not exceed decay.step_max = '%s'", a,
                        b);
    }
    return NF_OK;
}

/* The orientation: a tilt needs a 3D lattice, the front in the plane. */
static int check_orientation(const nf_case *c) {
    nf_lattice_params lp = c->lattice;
    nf_lattice_cell cell;
    lp.L0 = 1.0;
    NF_TRY(nf_lattice_cell_of(&lp, &cell));
    return NF_OK;
}

static int check_each_key(const nf_case *c) {
    /* Values set directly in C bypass the per-key checks: repeat them. */
    for (int i = 0; i < nf__case_nkeys; i++) {
        const key_def *k = &nf__case_keys[i];
        char v[64];
        if (k->type == KT_DOUBLE) {
            double x = *(const double *)nf__case_cfield(c, k);
            if (isnan(x) && !nf__case_strand_member(k) && !(k->flags & KF_AUTO))
                return nf__case_bad_value(k, nf__case_value_text(c, i, v, sizeof v),
                                          "not given");
            if (!isnan(x) && (!isfinite(x) || !nf__case_in_range(&k->r, x))) {
                nf__case_fmt_double(x, v, sizeof v);
                return nf__case_bad_value(k, v, "out of range");
            }
        } else if (k->type == KT_INT64) {
            int64_t x = *(const int64_t *)nf__case_cfield(c, k);
            if (!nf__case_in_range(&k->r, (double)x))
                return nf__case_bad_value(k, nf__case_value_text(c, i, v, sizeof v),
                                          "out of range");
        } else if (k->type == KT_STRING && (k->flags & KF_PETSC)) {
            NF_TRY(nf__case_check_petsc(k, (const char *)nf__case_cfield(c, k)));
        }
    }
    return NF_OK;
}

int nf_case_validate(const nf_case *c) {
    nf_strand_params p;
    nf_case_strand_params(c, &p);
    if (!nf__law_of((int)p.law))
        return nf_error(NF_EINVAL, "strand.law = %d: unknown law", (int)p.law);
    NF_TRY(check_2d_keys(c));
    NF_TRY(check_coarse_layout(c));
    NF_TRY(check_law_keys(c, &p));
    NF_TRY(check_strand_forms(&p));
    NF_TRY(check_steps(c));
    NF_TRY(check_orientation(c));
    return check_each_key(c);
}

/* sample.c - the one dispatcher above both dimensions (lattice.h,
 * coarse.h): a full or coarse-grained sample, built by the 2D or the 3D
 * builder of its lattice (builders.h). */
#include "geom/builders.h"

#include <stddef.h>

#include "netfrac/status.h"

int nf_lattice_build(const nf_lattice_params *p, nf_network **out) {
    *out = NULL;
    if (nf_lattice_dim(p->kind) == 3) return nf_lattice3d_build(p, out);
    return nf_lattice2d_build(p, out);
}

int nf_coarse_build(const nf_lattice_params *p, const nf_coarse_params *cp,
                    nf_network **out) {
    *out = NULL;
    const nf_coarse_params filled = nf_coarse_base_filled(cp);
    if (nf_lattice_dim(p->kind) == 3) return nf_coarse3d_build(p, &filled, out);
    return nf_coarse2d_build(p, &filled, out);
}

int nf_sample_build(const nf_lattice_params *p, const nf_coarse_params *cp,
                    const nf_strand *law, nf_network **out) {
    *out = NULL;
    if (!cp) return nf_lattice_build(p, out);
    nf_coarse_params c = *cp;
    nf_coarse_auto_layout(p->kind, law, &c);
    return nf_coarse_build(p, &c, out);
}

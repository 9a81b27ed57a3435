/* network.h - nodes, strands and the pure-shear sample they form.
 *
 * A network is what a lattice generator builds: reference node positions,
 * strands between node pairs, and the role of each node in the pure-shear
 * test (methods.md §3). It owns its arrays. Strand state that changes during
 * a run (broken flags) lives here too, so the pattern of the stiffness matrix
 * never changes when strands break.
 */
#ifndef NETFRAC_NETWORK_H
#define NETFRAC_NETWORK_H

#include <stdint.h>

/* Node roles (bit flags) for the pure-shear boundary conditions. In 3D the
 * grips hold z too (bottom and top clamped); z on the sides stays free. */
enum {
    NF_NODE_BOTTOM = 1, /* clamped: x, y (and z) fixed */
    NF_NODE_TOP = 2,    /* x (and z) fixed, y moved with the grip to height h */
    NF_NODE_LEFT = 4,   /* x fixed, y free */
    NF_NODE_RIGHT = 8   /* x fixed, y free */
};

typedef struct nf_network {
    int dim; /* spatial dimension, 2 or 3 */
    int64_t n_nodes;
    int64_t n_strands;
    double *X;         /* reference positions, size dim*n_nodes [length] */
    uint8_t *role;     /* NF_NODE_* flags, size n_nodes */
    int64_t *master;   /* size 2*n_nodes: a hanging node of a coarse-graining
                          transition stays at the midpoint of the nodes
                          master[2i], master[2i+1]; -1, -1 for a free node */
    int64_t *ends;     /* strand s joins ends[2s] and ends[2s+1], size 2*n_strands */
    int32_t *level;    /* coarse-graining level (0 = fine, may break), size n_strands */
    double *span;      /* m: the strand stands for m in series, size n_strands */
    double *weight;    /* w: ... and carries F(L) = w f(L/m), size n_strands;
                          fine strands m = w = 1; level l in the bulk m = 2^l,
                          w = m^(d-1) (methods.md §5) */
    uint8_t *broken;   /* 1 = removed (notch or rupture), size n_strands */
    uint8_t *crossing; /* 1 = crosses the crack plane y = h0/2, size n_strands */
    double *offset;    /* NULL, or size dim*n_strands: a constant added to the
                          end-to-end vector of strand s, x_b - x_a + offset_s
                          (a strand that wraps round a periodic z boundary
                          carries +-t0 e_z; all others 0) */
    double L0;         /* lattice spacing = strand initial length [length] */
    double h0, w0;     /* sample height and width [length] */
    double t0;         /* 3D: thickness along z [length]; 0 in 2D */
    int z_periodic;    /* 3D: 1 = the z faces are periodic (period t0), 0 = free */
    double y_crack;    /* crack plane height [length] */
    int64_t n_notched; /* strands removed to make the notch */
} nf_network;

/* Allocate a network with room for n_nodes and n_strands (counts set, arrays
 * zeroed). Returns NF_ENOMEM on failure with *out = NULL. */
int nf_network_create(int dim, int64_t n_nodes, int64_t n_strands, nf_network **out);
void nf_network_destroy(nf_network **net);

/* Deep copy. */
int nf_network_copy(const nf_network *src, nf_network **out);

/* Allocate net->offset (zeroed) if it is NULL. NF_ENOMEM on failure. */
int nf_network_offsets_alloc(nf_network *net);

/* End-to-end vector v (size dim) of strand s at positions x (size
 * dim*n_nodes), offset included; returns its length. */
double nf_network_strand_vector(const nf_network *net, const double *x, int64_t s,
                                double *v);

/* Remove dangling and unreachable nodes (network.c); the masters of a kept
 * hanging node are kept. *net is replaced by the pruned copy (or left as it
 * is when nothing goes). NF_OK or NF_ENOMEM. */
int nf_network_prune(nf_network **net);

/* Reference length of strand s. */
double nf_network_strand_length0(const nf_network *net, int64_t s);

/* Reference area of a section y = const (the crack plane): w0 in 2D (per
 * unit thickness), w0 * t0 in 3D [length^(d-1)]. The nominal stress is the
 * grip force over it, gamma0 the work over it. */
double nf_network_section(const nf_network *net);

#endif

/* coarse3d.c - coarse-grained 3D samples: a periodic slab one cube cell
 * thick, coarse-grained in x and y (coarse.h; methods.md §7).
 *
 * Why a one-cell slab: with periodic z faces the equilibrium is invariant
 * under the z-translation by one cube edge a (measured: the answer does not
 * depend on network.thickness, tests/test_puretest.c), so a slab of period a
 * holds the whole answer. A coarse strand of level l (m = 2^l) stands for m
 * fine strands in series; a coarse cell of edge m a in x and y replaces
 * m^2 fine cells of the slab, so its strands carry F(L) = m f(L/m) (weight
 * w = m: m^(d-1) = m^2 in parallel in a cube of edge m a, of which the slab
 * of thickness a holds 1/m). Under an affine deformation each coarse cell
 * then has exactly the energy of the m^2 fine cells it replaces.
 *
 * simple_cubic: the periodic slab is the square lattice of spacing a in x-y
 *   with the z strands joining a node to its own image (constant length a, no
 *   energy, dropped): the 2D square coarse network (coarse.c), lifted to z = 0.
 * bcc: the square cell tree of coarse.c (edge m a per leaf; 2:1 balance;
 *   cells that cross a side or a grip are refined, a cell whose edge lies on
 *   one keeps its level) filled with bcc cells: the 4 corners and
 *   the body centre of each leaf are nodes, and the centre is joined to each
 *   corner by two strands, with z components +-m a/2 (the two corners above
 *   and below, one node in the slab). Every strand belongs to one leaf, so
 *   no weights are shared. Coarse nodes are fine lattice sites: a coarse
 *   centre (m >= 2) is a fine corner, at z = 0; fine centres sit at z = a/2.
 *   A corner of a finer leaf at the midpoint of a coarser leaf's edge is a
 *   hanging node tied to that edge's midpoint. The cells on the crack plane
 *   behind the tip are fine (nf_coarse_square_leaves), so no coarse cell is
 *   cut by the notch: a tie across it would bridge the crack, and a skipped
 *   tie would leave a loose, floppy node.
 * diamond: refused; its coarse atoms at 2a (fcc + (1/4,1/4,1/4)) are not
 *   fine diamond sites, so coarse and fine levels do not share nodes.
 * Roles, crack plane, notch and pruning as in lattice3d.c: LEFT/RIGHT are
 * the nodes within a of a side (where a coarse cell meets the side, its
 * corners on it; the fine lattice also holds its first centres).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lattice3d.h"
#include "netfrac/coarse.h"
#include "netfrac/status.h"

#define TOL 1e-9 /* position tolerance / a */

static int validate(const nf_lattice_params *p) {
    if (p->kind == NF_LATTICE_DIAMOND)
        return nf_error(
            NF_EINVAL,
            "network.coarse = auto with network.lattice = diamond: not "
            "available (the coarse diamond's atoms are not fine lattice sites); "
            "use network.coarse = off");
    if (p->kind != NF_LATTICE_SIMPLE_CUBIC && p->kind != NF_LATTICE_BCC)
        return nf_error(NF_EINVAL, "network.lattice = %s: not a 3D lattice",
                        nf_lattice_name(p->kind));
    if (p->z_faces != NF_Z_PERIODIC)
        return nf_error(
            NF_EINVAL, "network.z_faces = free with network.coarse = auto: the coarse 3D "
                       "sample is a periodic slab (network.z_faces = periodic)");
    if (p->thickness != 1)
        return nf_error(
            NF_EINVAL,
            "network.thickness = %lld with network.coarse = auto: the coarse 3D "
            "slab is one cube cell thick (a periodic answer does not depend on "
            "the thickness); set network.thickness = 1",
            (long long)p->thickness);
    if (fmod(p->angle, 360.0) != 0.0)
        return nf_error(NF_EINVAL,
                        "network.angle = %g with network.coarse = auto: coarse-graining "
                        "needs angle 0 (rotated lattices: network.coarse = off)",
                        p->angle);
    if (!nf_lattice_about_z(p))
        return nf_error(NF_EINVAL,
                        "network.crack_plane = '%d %d %d', network.crack_front = '%d %d "
                        "%d' with network.coarse = auto: coarse-graining needs the "
                        "default orientation (0 1 0), [0 0 1] (tilted lattices: "
                        "network.coarse = off)",
                        p->plane[0], p->plane[1], p->plane[2], p->front[0], p->front[1],
                        p->front[2]);
    return NF_OK;
}

/* simple cubic: the square coarse network lifted to 3D. */
static int build_simple_cubic(const nf_lattice_params *p, const nf_coarse_params *cp,
                              nf_network **out) {
    nf_lattice_params q = *p;
    q.kind = NF_LATTICE_SQUARE;
    nf_network *flat = NULL;
    NF_TRY(nf_coarse_build(&q, cp, &flat));
    nf_network *net = NULL;
    int rc = nf_network_create(3, flat->n_nodes, flat->n_strands, &net);
    if (rc < 0) {
        nf_network_destroy(&flat);
        return rc;
    }
    for (int64_t i = 0; i < flat->n_nodes; i++) {
        net->X[3 * i] = flat->X[2 * i], net->X[3 * i + 1] = flat->X[2 * i + 1];
        net->role[i] = flat->role[i];
    }
    memcpy(net->master, flat->master, 2 * (size_t)flat->n_nodes * sizeof *net->master);
    size_t ns = (size_t)flat->n_strands;
    memcpy(net->ends, flat->ends, 2 * ns * sizeof *net->ends);
    memcpy(net->level, flat->level, ns * sizeof *net->level);
    memcpy(net->span, flat->span, ns * sizeof *net->span);
    memcpy(net->weight, flat->weight, ns * sizeof *net->weight);
    memcpy(net->broken, flat->broken, ns * sizeof *net->broken);
    memcpy(net->crossing, flat->crossing, ns * sizeof *net->crossing);
    net->L0 = flat->L0, net->h0 = flat->h0, net->w0 = flat->w0;
    net->y_crack = flat->y_crack, net->n_notched = flat->n_notched;
    net->t0 = p->L0; /* a = L0 */
    net->z_periodic = 1;
    nf_network_destroy(&flat);
    *out = net;
    return NF_OK;
}

/* ---- bcc ------------------------------------------------------------------ */

/* Sites in half cube edges (P, Q): corners at even, fine centres at odd. */
typedef struct sites {
    int64_t P0, Q0, nP, nQ; /* the index box */
    int64_t *node;          /* node of (P, Q) or -1 */
} sites;

static int64_t *site(sites *S, int64_t P, int64_t Q) {
    if (P < S->P0 || P >= S->P0 + S->nP || Q < S->Q0 || Q >= S->Q0 + S->nQ) return NULL;
    return &S->node[(Q - S->Q0) * S->nP + (P - S->P0)];
}

typedef struct strands {
    int64_t n, cap;
    int64_t *ends;
    int *level;
    double *dz; /* z component of the strand vector / a */
} strands;

static int strand_add(strands *T, int64_t a, int64_t b, int level, double dz) {
    if (T->n == T->cap) {
        int64_t cap = T->cap ? 2 * T->cap : 4096;
        int64_t *e = realloc(T->ends, 2 * (size_t)cap * sizeof *e);
        if (!e) return NF_ENOMEM;
        T->ends = e;
        int *l = realloc(T->level, (size_t)cap * sizeof *l);
        if (!l) return NF_ENOMEM;
        T->level = l;
        double *z = realloc(T->dz, (size_t)cap * sizeof *z);
        if (!z) return NF_ENOMEM;
        T->dz = z;
        T->cap = cap;
    }
    T->ends[2 * T->n] = a, T->ends[2 * T->n + 1] = b;
    T->level[T->n] = level, T->dz[T->n] = dz;
    T->n++;
    return NF_OK;
}

static int build_bcc(const nf_lattice_params *p, const nf_coarse_params *cp,
                     nf_network **out) {
    const double a = nf_lattice_cube_edge(p->kind, p->L0);
    const double H = 0.5 * (double)p->layers, W = p->width_ratio * H; /* units of a */
    const double y_crack = 0.5 * ((double)(p->layers / 2) + 0.5);
    nf_coarse_params tree = *cp; /* the tree's unit is a; fine_radius is in L0 */
    tree.fine_radius = cp->fine_radius * p->L0 / a;
    nf_coarse_leaf *L = NULL;
    int64_t nL = 0;
    NF_TRY(nf_coarse_square_leaves(W, H, cp->tip_fraction * W, y_crack, &tree, &L, &nL));
    sites S = {0};
    strands T = {0};
    nf_network *net = NULL;
    double *X = NULL;
    int64_t *master = NULL;
    int rc = NF_OK;
    /* the site box */
    int64_t Pmin = INT64_MAX, Pmax = INT64_MIN, Qmin = INT64_MAX, Qmax = INT64_MIN;
    for (int64_t k = 0; k < nL; k++) {
        int64_t m = INT64_C(1) << L[k].level;
        Pmin = L[k].i * 2 * m < Pmin ? L[k].i * 2 * m : Pmin;
        Pmax = (L[k].i + 1) * 2 * m > Pmax ? (L[k].i + 1) * 2 * m : Pmax;
        Qmin = L[k].j * 2 * m < Qmin ? L[k].j * 2 * m : Qmin;
        Qmax = (L[k].j + 1) * 2 * m > Qmax ? (L[k].j + 1) * 2 * m : Qmax;
    }
    S.P0 = Pmin, S.Q0 = Qmin, S.nP = Pmax - Pmin + 1, S.nQ = Qmax - Qmin + 1;
    S.node = malloc((size_t)(S.nP * S.nQ) * sizeof *S.node);
    if (!S.node) goto oom;
    for (int64_t k = 0; k < S.nP * S.nQ; k++)
        S.node[k] = -1;
    /* nodes: corners and centres of the leaves inside the sample */
    int64_t nN = 0;
    for (int pass = 0; pass < 2; pass++) {
        for (int64_t k = 0; k < nL; k++) {
            int64_t m = INT64_C(1) << L[k].level, P = 2 * m * L[k].i, Q = 2 * m * L[k].j;
            const int64_t cP[5] = {P, P + 2 * m, P + 2 * m, P, P + m};
            const int64_t cQ[5] = {Q, Q, Q + 2 * m, Q + 2 * m, Q + m};
            for (int v = 0; v < 5; v++) {
                double x = 0.5 * (double)cP[v], y = 0.5 * (double)cQ[v];
                if (x < -TOL || x > W + TOL || y < -TOL || y > H + TOL) continue;
                int64_t *s = site(&S, cP[v], cQ[v]);
                if (pass == 0) {
                    if (*s < 0) *s = nN++;
                } else {
                    X[3 * *s] = x * a, X[3 * *s + 1] = y * a;
                    X[3 * *s + 2] = (cP[v] & 1) ? 0.5 * a : 0.0; /* fine centres */
                }
            }
        }
        if (pass == 0) {
            X = calloc(3 * ((size_t)nN + 1), sizeof *X);
            master = malloc(2 * ((size_t)nN + 1) * sizeof *master);
            if (!X || !master) goto oom;
            for (int64_t i = 0; i < 2 * nN; i++)
                master[i] = -1;
        }
    }
    /* strands: centre to each corner, twice (z = -m a/2 and +m a/2) */
    for (int64_t k = 0; k < nL; k++) {
        int64_t m = INT64_C(1) << L[k].level, P = 2 * m * L[k].i, Q = 2 * m * L[k].j;
        int64_t *c = site(&S, P + m, Q + m);
        if (!c || *c < 0) continue;
        const int64_t cP[4] = {P, P + 2 * m, P + 2 * m, P},
                      cQ[4] = {Q, Q, Q + 2 * m, Q + 2 * m};
        for (int v = 0; v < 4; v++) {
            int64_t *q = site(&S, cP[v], cQ[v]);
            if (!q || *q < 0) continue;
            for (int sgn = -1; sgn <= 1; sgn += 2)
                if (strand_add(&T, *c, *q, L[k].level, 0.5 * (double)(sgn * m)) < 0)
                    goto oom;
        }
        /* hanging nodes: the midpoint of an edge of this leaf that is a node */
        if (L[k].level == 0) continue;
        for (int v = 0; v < 4; v++) {
            int w = (v + 1) % 4;
            int64_t *ea = site(&S, cP[v], cQ[v]), *eb = site(&S, cP[w], cQ[w]);
            int64_t *mid = site(&S, (cP[v] + cP[w]) / 2, (cQ[v] + cQ[w]) / 2);
            if (!ea || !eb || !mid || *ea < 0 || *eb < 0 || *mid < 0) continue;
            double ya = 0.5 * (double)cQ[v], yb = 0.5 * (double)cQ[w];
            double xa = 0.5 * (double)cP[v];
            if ((ya - y_crack) * (yb - y_crack) < 0 && xa < p->notch * W)
                continue; /* across the notch: the midpoint is on a crack face */
            master[2 * *mid] = *ea, master[2 * *mid + 1] = *eb;
        }
    }
    rc = nf_network_create(3, nN, T.n, &net);
    if (rc >= 0) rc = nf_network_offsets_alloc(net);
    if (rc < 0) goto fail;
    memcpy(net->X, X, 3 * (size_t)nN * sizeof *X);
    memcpy(net->master, master, 2 * (size_t)nN * sizeof *master);
    for (int64_t s = 0; s < T.n; s++) {
        int64_t i = T.ends[2 * s], j = T.ends[2 * s + 1];
        double m = ldexp(1.0, T.level[s]);
        net->ends[2 * s] = i, net->ends[2 * s + 1] = j;
        net->level[s] = T.level[s];
        net->span[s] = m, net->weight[s] = m;
        /* the strand vector's z is dz a: offset = dz a - (z_j - z_i) */
        net->offset[3 * s + 2] = T.dz[s] * a - (X[3 * j + 2] - X[3 * i + 2]);
    }
    net->L0 = p->L0;
    net->h0 = H * a, net->w0 = W * a, net->t0 = a;
    net->z_periodic = 1;
    net->y_crack = y_crack * a;
    for (int64_t v = 0; v < nN; v++) {
        if (master[2 * v] >= 0) continue; /* hanging nodes follow their masters */
        double x = X[3 * v] / a, y = X[3 * v + 1] / a;
        uint8_t role = 0;
        if (y < TOL) role |= NF_NODE_BOTTOM;
        if (y > H - TOL) role |= NF_NODE_TOP;
        if (x < 1.0 - TOL) role |= NF_NODE_LEFT;
        if (x > W - 1.0 + TOL) role |= NF_NODE_RIGHT;
        net->role[v] = role;
    }
    nf_lattice_mark_crack(net, p->notch * W * a);
    rc = nf_network_prune(&net);
    if (rc < 0) goto fail;
    *out = net;
    net = NULL;
    goto done;
oom:
    rc = nf_error(NF_ENOMEM, "out of memory building the coarse-grained bcc sample");
fail:
    nf_network_destroy(&net);
done:
    free(L), free(S.node), free(T.ends), free(T.level), free(T.dz), free(X), free(master);
    return rc;
}

int nf_coarse3d_build(const nf_lattice_params *p, const nf_coarse_params *cp,
                      nf_network **out) {
    *out = NULL;
    NF_TRY(validate(p));
    if (p->kind == NF_LATTICE_SIMPLE_CUBIC) return build_simple_cubic(p, cp, out);
    return build_bcc(p, cp, out);
}

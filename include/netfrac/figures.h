/* figures.h - the standard figures of netfrac, composed with plot.h: the
 * collapse of gamma0/M against f_f L_f, alpha against n_loop - 2, the network
 * at h_c coloured by stored strand energy, the strand laws across K2/K1 and
 * the loading curves. Each writes PATH.png and PATH.svg (plot.h). */
#ifndef NETFRAC_FIGURES_H
#define NETFRAC_FIGURES_H

#include "netfrac/fit.h"
#include "netfrac/puretest.h"
#include "netfrac/strand.h"

/* Log-log gamma0/M against f_f L_f: one marker shape and colour per lattice
 * with its fitted line gamma0/M = alpha f_f L_f, and the Lake-Thomas
 * prediction gamma0/M = U_strand of every case for contrast. */
int nf_figure_collapse(const nf_fit_data *d, const nf_fit_lattice *lat, int n_lat,
                       const char *path);

/* alpha of each 2D lattice (with its spread over the cases) against
 * n_loop - 2, and the fit alpha = c (n_loop - 2). */
int nf_figure_alpha_loop(const nf_fit_lattice *lat, int n_lat, const nf_fit_loop *loop,
                         const char *path);

/* The notched network at h_c coloured by stored energy / U_strand (a coarse
 * strand of span m: u(L/m), the energy of each fine strand it stands for),
 * on a fixed scale 0 .. 1: the crack-tip region (tip = 1: a few L_f around
 * the critical strand) or the whole sample (tip = 0). */
int nf_figure_network(const nf_state *critical, const nf_strand *s,
                      const nf_puretest_result *r, int tip, const char *path);

/* Normalised force-length curves f/f_f against L/L_f of the m-FJC law at the
 * rupture point of s (its f_f, L_f, L0 and, when m-FJC, Lx/L_f) for the
 * K2/K1 values given, with s itself drawn dashed in black. */
int nf_figure_strand_laws(const nf_strand *s, const double *K2_over_K1, int n,
                          const char *path);

/* Nominal stress s = grip force / w0 against h/h0 of both samples, with the
 * critical height marked. */
int nf_figure_loading(const nf_curve *notched, const nf_curve *unnotched,
                      const nf_puretest_result *r, const char *path);

#endif

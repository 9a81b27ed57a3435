/* mfjc.h - the m-FJC's inner functions (mfjc.c), private to src/ and its
 * tests. */
#ifndef NETFRAC_LAW_MFJC_H
#define NETFRAC_LAW_MFJC_H

/* nf__mfjc_x: the x = f/K1 at which
 * Lang(x)(1 + kappa x) = Q (Q > 0, kappa = K1/K2), and the Newton steps taken.
 * nf__mfjc_terms: at x >= 0, by the series (closed = 0) or the closed forms
 * (closed = 1): out = {Lang, Lang', ln(sinh x/x), G, A = x Lang - ln(sinh x/x),
 * B = x^2 Lang - G}, G(x) = int_0^x (t coth t - 1) dt. */
double nf__mfjc_x(double Q, double kappa, int *iters);
void nf__mfjc_terms(double x, int closed, double out[6]);

#endif

/* bench_threads.c - the OpenMP assembly gain: the time of one evaluation of
 * energy, gradient and Hessian (nf_system_eval) with 1 and with 2 threads on
 * the same network, interleaved (1, 2, 1, 2, ...) so a change in the
 * machine's load hits both alike; prints each mean and the ratio.
 * Usage: bench_threads CASE.ini [repeats] [rounds]
 * (e.g. examples/coarse_reference.ini: the 4000-layer coarse sample) */
#include <stdio.h>
#include <stdlib.h>

#include "netfrac/assembly.h"
#include "netfrac/coarse.h"
#include "netfrac/config.h"
#include "netfrac/lattice.h"
#include "netfrac/newton.h"
#include "netfrac/status.h"

int main(int argc, char **argv) {
    if (argc < 2) {
        fprintf(stderr, "usage: bench_threads CASE.ini [repeats] [rounds]\n");
        return 2;
    }
    nf_case c;
    nf_case_default(&c);
    nf_strand_params sp;
    nf_strand *law = NULL;
    if (nf_case_read_file(&c, argv[1]) < 0 || nf_case_strand_params(&c, &sp) < 0 ||
        nf_strand_create(&sp, &law) < 0)
        return fprintf(stderr, "%s\n", nf_error_message()), 2;
    int reps = argc > 2 ? atoi(argv[2]) : 40, rounds = argc > 3 ? atoi(argv[3]) : 3;
    nf_strand_info in;
    nf_strand_get_info(law, &in);
    c.lattice.L0 = in.L0;
    nf_network *net = NULL;
    nf_coarse_params cp = c.coarse;
    cp.tip_fraction = c.lattice.notch;
    int rc = nf_sample_build(&c.lattice, c.coarse_mode == NF_COARSE_AUTO ? &cp : NULL, law,
                             &net);
    if (rc < 0) return fprintf(stderr, "%s\n", nf_error_message()), 1;
    nf_system *sys[2] = {NULL, NULL};
    double *x = NULL, t[2] = {0, 0};
    for (int k = 0; k < 2; k++)
        if (nf_system_create(net, law, k + 1, &sys[k]) < 0)
            return fprintf(stderr, "%s\n", nf_error_message()), 1;
    x = malloc(sizeof(double) * (size_t)sys[0]->n_full);
    if (!x) return fprintf(stderr, "out of memory\n"), 1;
    for (int64_t k = 0; k < sys[0]->n_full; k++) /* a stretched affine state */
        x[k] = net->X[k] * (k % 2 ? 1.3 : 1.0);
    for (int r = 0; r < rounds; r++)
        for (int k = 0; k < 2; k++) {
            double U, t0 = nf_clock();
            for (int q = 0; q < reps; q++)
                nf_system_eval(sys[k], x,
                               NF_EVAL_ENERGY | NF_EVAL_GRADIENT | NF_EVAL_HESSIAN, &U);
            t[k] += nf_clock() - t0;
        }
    int64_t n = (int64_t)reps * rounds;
    printf("%lld nodes, %lld strands: assembly %.4f s (1 thread), %.4f s (2 threads), "
           "ratio 1/2 threads %.2f\n",
           (long long)net->n_nodes, (long long)net->n_strands, t[0] / n, t[1] / n,
           t[0] / t[1]);
    free(x);
    nf_system_destroy(&sys[0]);
    nf_system_destroy(&sys[1]);
    nf_network_destroy(&net);
    nf_strand_destroy(&law);
    return 0;
}

/* Host cost of one l1_ctrl_step of an export (docs/DEPLOY.md): the recorded inputs
   stepped from rest, best of 30 passes. Built by benches/deploy_c.py with
   cc -std=c99 -O2 -ffp-contract=off. */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <time.h>

#include "l1_ctrl_vectors.h"

int main(void)
{
    static l1_ctrl_instance s;
    volatile l1_ctrl_real sink = 0;
    double best = 1e30;
    int pass;
    for (pass = 0; pass < 30; ++pass) {
        struct timespec a, b;
        uint32_t t;
        double ns;
        l1_ctrl_init(&s, &l1_ctrl_design_data);
        clock_gettime(CLOCK_MONOTONIC, &a);
        for (t = 0; t < L1_CTRL_VEC_STEPS; ++t) {
            const l1_ctrl_real *in = l1_ctrl_vec_in[t];
            sink += l1_ctrl_step(&s, in, in[L1_CTRL_N], in[L1_CTRL_N + 1]);
        }
        clock_gettime(CLOCK_MONOTONIC, &b);
        ns = ((double)(b.tv_sec - a.tv_sec) * 1e9 + (double)(b.tv_nsec - a.tv_nsec)) /
             L1_CTRL_VEC_STEPS;
        best = ns < best ? ns : best;
    }
    printf("%.1f\n", best);
    return 0;
}

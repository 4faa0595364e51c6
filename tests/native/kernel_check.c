/* Checks of the native per-step code (the sample step, the block covariance, the normal
 * stream), linked directly with the core sources and built with the FMU's optimisation
 * flags. Each command prints numbers, one %.17g per line, for tests/test_native_kernels.py
 * to compare:
 *   kernel_check run all|defaults N        outputs of a run of N steps (every 7th step):
 *                                          0.01 s steps with 0.5 s and 0.37 s ones between
 *                                          (runs of 250 and 48 of them: blocks that end,
 *                                          and blocks and sigma chunks cut short)
 *   kernel_check normals SEED POS N        N normals of the stream of SEED from POS
 *   kernel_check philox K0 K1 C0 C1 C2 C3  the four words of one Philox4x64-10 block */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sins_core.h"
#include "sins_philox.h"

static SinsStepper stepper;

static void all_sources(SinsParams *p)
{
    p->mode = SINS_EARTH_RATE;
    p->gyro.turn_on_bias_sigma = 2e-5;
    p->gyro.markov_bias_sigma = 1e-5;
    p->gyro.random_walk = 1e-6;
    p->accel.turn_on_bias_sigma = 1e-3;
    p->accel.markov_bias_sigma = 5e-4;
    p->accel.random_walk = 1e-5;
}

static int run(const char *config, long steps)
{
    SinsParams p;
    double out[SINS_N_OUTPUTS];
    long k;
    int i;
    sins_params_default(&p);
    if (strcmp(config, "all") == 0) {
        all_sources(&p);
    }
    if (sins_stepper_init(&stepper, &p) != 0) {
        return 1;
    }
    for (k = 0; k < steps; ++k) {
        /* blocks of repeated steps, broken by other sizes (one-off steps, new blocks) */
        const double h = k % 300 == 299 ? 0.5 : k % 300 == 250 ? 0.37 : 0.01;
        if (sins_stepper_step(&stepper, h) != 0) {
            return 1;
        }
        if (k % 7 == 0) {
            sins_stepper_outputs(&stepper, out);
            for (i = 0; i < SINS_N_OUTPUTS; ++i) {
                printf("%.17g\n", out[i]);
            }
        }
    }
    return 0;
}

int main(int argc, char **argv)
{
    int i;
    if (argc == 4 && strcmp(argv[1], "run") == 0) {
        const int rc = run(argv[2], atol(argv[3]));
        sins_stepper_release(&stepper);
        return rc;
    }
    if (argc == 5 && strcmp(argv[1], "normals") == 0) {
        SinsNormalStream s;
        unsigned count = (unsigned)strtoul(argv[4], NULL, 10);
        double *out = malloc(count * sizeof *out);
        if (out == NULL) {
            return 2;
        }
        sins_normals_init(&s, strtoull(argv[2], NULL, 10));
        sins_normals_seek(&s, strtoull(argv[3], NULL, 10));
        sins_normals_take(&s, out, count);
        for (i = 0; i < (int)count; ++i) {
            printf("%.17g\n", out[i]);
        }
        free(out);
        return 0;
    }
    if (argc == 8 && strcmp(argv[1], "philox") == 0) {
        const uint64_t key[2] = {strtoull(argv[2], NULL, 10), strtoull(argv[3], NULL, 10)};
        uint64_t ctr[4], word[4];
        for (i = 0; i < 4; ++i) {
            ctr[i] = strtoull(argv[4 + i], NULL, 10);
        }
        sins_philox4x64_10(ctr, key, word);
        for (i = 0; i < 4; ++i) {
            printf("%llu\n", (unsigned long long)word[i]);
        }
        return 0;
    }
    fprintf(stderr, "usage: see the comment at the top of kernel_check.c\n");
    return 1;
}

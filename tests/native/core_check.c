/* Checks of the native model core that the FMI interface cannot see, linked directly with
 * the core sources (no FMI): the discretisation cache computes Phi, Gamma, Qd and S once per
 * distinct step size; a step size that repeats costs no new discretisation, also after
 * more distinct sizes than the cache holds have come and gone; and the exact
 * discretisation makes one 9 s step equal nine 1 s steps to rounding; the covariance builds
 * its block operators once per repeated step size, also when a few sizes take turns.
 * Prints "ok" and exits 0 when every check holds.
 * "core_check canonical STEP TIME ..." instead prints sins_canonical_step of each pair (one
 * %.17g per line), for comparison with discretize.canonical_step. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sins_core.h"

#define CHECK(cond)                                                                            \
    do {                                                                                       \
        if (!(cond)) {                                                                         \
            fprintf(stderr, "check failed: %s (line %d)\n", #cond, __LINE__);                  \
            return 1;                                                                          \
        }                                                                                      \
    } while (0)

static SinsStepper a, b;

int main(int argc, char **argv)
{
    SinsParams p;
    double out_a[SINS_N_OUTPUTS], out_b[SINS_N_OUTPUTS];
    int k;
    if (argc > 1 && strcmp(argv[1], "canonical") == 0) {
        for (k = 2; k + 1 < argc; k += 2) {
            const double step = strtod(argv[k], NULL), time = strtod(argv[k + 1], NULL);
            printf("%.17g\n", sins_canonical_step(step, time));
        }
        return 0;
    }
    sins_params_default(&p);
    p.mode = SINS_EARTH_RATE;
    p.gyro.markov_bias_sigma = 1e-5;
    p.accel.random_walk = 1e-5;
    p.noise_enabled = 0; /* deterministic: the two runs must agree */
    p.gyro.bias[0] = 1e-5;
    CHECK(sins_params_validate(&p, NULL, 0) == 0);
    sins_stepper_init(&a, &p);
    for (k = 0; k < 100; ++k) {
        CHECK(sins_stepper_step(&a, 0.01) == 0);
    }
    CHECK(a.cache_misses == 1);
    for (k = 0; k < 10; ++k) {
        CHECK(sins_stepper_step(&a, 0.5) == 0);
        CHECK(sins_stepper_step(&a, 0.01) == 0);
    }
    CHECK(a.cache_misses == 2);
    for (k = 0; k < SINS_CACHE_SIZE + 3; ++k) { /* more sizes than the cache holds */
        CHECK(sins_stepper_step(&a, 0.1 + 0.01 * k) == 0);
        CHECK(sins_stepper_step(&a, 0.01) == 0); /* in use all along: never evicted */
    }
    CHECK(a.cache_misses == 2 + SINS_CACHE_SIZE + 3);

    sins_stepper_init(&a, &p); /* sizes in turn, each repeated: a block each time */
    for (k = 0; k < 60; ++k) {
        CHECK(sins_stepper_step(&a, 0.01 * (1 + (k / 2) % SINS_BLOCK_CACHE)) == 0);
    }
    CHECK(a.covariance.builds == SINS_BLOCK_CACHE);

    sins_stepper_init(&a, &p);
    sins_stepper_init(&b, &p);
    CHECK(sins_stepper_step(&a, 9.0) == 0);
    for (k = 0; k < 9; ++k) {
        CHECK(sins_stepper_step(&b, 1.0) == 0);
    }
    sins_stepper_outputs(&a, out_a);
    sins_stepper_outputs(&b, out_b);
    for (k = 0; k < SINS_N_OUTPUTS; ++k) {
        CHECK(fabs(out_a[k] - out_b[k]) <= 1e-12 * fabs(out_b[k]) + 1e-300);
    }
    printf("ok\n");
    return 0;
}

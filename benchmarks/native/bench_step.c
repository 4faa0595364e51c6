/* Raw cost of one model step in C (no FMI, no outputs): argv[1] steps of 0.01 s, best of
 * argv[2] runs; prints ns per step. argv[3] "all" (default): every sensor error source
 * active, earth_rate mode (the 27-state model); "defaults": the FMU's defaults (9 states). */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "sins_core.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    const long steps = argc > 1 ? atol(argv[1]) : 18000;
    const int repeats = argc > 2 ? atoi(argv[2]) : 3;
    static SinsStepper s;
    SinsParams p;
    double best = 1e300, out[SINS_N_OUTPUTS], check = 0.0;
    int r;
    long k;
    sins_params_default(&p);
    if (argc > 3 && strcmp(argv[3], "defaults") == 0) {
        goto run;
    }
    p.mode = SINS_EARTH_RATE;
    p.gyro.turn_on_bias_sigma = 2e-5;
    p.gyro.markov_bias_sigma = 1e-5;
    p.gyro.random_walk = 1e-6;
    p.accel.turn_on_bias_sigma = 1e-3;
    p.accel.markov_bias_sigma = 5e-4;
    p.accel.random_walk = 1e-5;
run:
    for (r = 0; r < repeats; ++r) {
        double start;
        if (sins_stepper_init(&s, &p) != 0) {
            return 1;
        }
        sins_stepper_step(&s, 0.01); /* discretise outside the timed loop, as Python does */
        start = now();
        for (k = 0; k < steps; ++k) {
            sins_stepper_step(&s, 0.01);
        }
        if (now() - start < best) {
            best = now() - start;
        }
        sins_stepper_outputs(&s, out);
        check += out[0];
    }
    printf("%d states: %.1f ns/step (checksum %g)\n", s.sys.n, best / (double)steps * 1e9, check);
    return 0;
}

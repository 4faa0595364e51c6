/* Per-step propagation of the SINS error model (see sins_core.h). */
#include "sins_core.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sins_kernels.h"

double sins_canonical_step(double step, double time)
{
    const double jitter = 16.0 * 2.220446049250313e-16 * (1.0 + fabs(time) / step);
    int digits = (int)(-log10(jitter)); /* truncation toward zero, as Python's int() */
    char text[40];
    digits = digits < 6 ? 6 : digits > 15 ? 15 : digits;
    /* correctly rounded decimal text and back, as Python's float(f"{step:.{digits}g}") */
    snprintf(text, sizeof text, "%.*g", digits, step);
    return strtod(text, NULL);
}

/* The rounded step for the raw step h: remembered per raw value, because the decimal
 * round trip costs more than the rest of a small model's step. */
static double rounded_step(SinsStepper *s, double h)
{
    uint64_t bits;
    unsigned slot;
    memcpy(&bits, &h, sizeof bits);
    slot = (unsigned)((bits ^ (bits >> 17) ^ (bits >> 31)) % SINS_STEP_MEMO);
    if (s->memo_canonical[slot] == 0.0 || s->memo_raw[slot] != h) {
        s->memo_raw[slot] = h;
        s->memo_canonical[slot] = sins_canonical_step(h, s->time);
    }
    return s->memo_canonical[slot];
}

void sins_stepper_init(SinsStepper *s, const SinsParams *p)
{
    int rows[SINS_N_ERROR], m = 0, i;
    memset(s, 0, sizeof *s);
    s->params = *p;
    sins_build_system(p, &s->sys);
    for (i = 0; i < SINS_N_ERROR; ++i) {
        if (s->sys.error_index[i] >= 0) {
            s->sigma_output[m] = SINS_OUT_SIGMA + i;
            rows[m++] = s->sys.error_index[i];
        }
    }
    sins_covariance_init(&s->covariance, s->sys.n, rows, m);
    sins_stepper_reset(s);
}

void sins_stepper_reset(SinsStepper *s)
{
    const SinsSystem *sys = &s->sys;
    const int n = sys->n;
    int i;
    s->time = 0.0;
    s->steps = 0;
    double *z;
    s->current = 0;
    z = s->work[0];
    memcpy(z, sys->initial_mean, (size_t)n * sizeof *z);
    sins_normals_init(&s->normals, (uint64_t)s->params.seed);
    if (s->params.noise_enabled) {
        for (i = 0; i < n; ++i) {
            if (sys->initial_sigma[i] > 0.0) {
                double draw;
                sins_normals_take(&s->normals, &draw, 1);
                z[i] += sys->initial_sigma[i] * draw;
            }
        }
    }
    {
        double p0[SINS_MAX_STATES * SINS_MAX_STATES] = {0.0};
        for (i = 0; i < n; ++i) {
            p0[i * n + i] = sys->initial_sigma[i] * sys->initial_sigma[i];
        }
        sins_covariance_reset(&s->covariance, p0);
    }
    sins_stepper_set_external(s, s->external);
}

void sins_stepper_set_external(SinsStepper *s, const double external[SINS_N_INPUTS])
{
    int k;
    double copy[SINS_N_INPUTS];
    memcpy(copy, external, sizeof copy); /* external may alias s->external */
    for (k = 0; k < 3; ++k) {
        s->u[k] = s->params.gyro.bias[k] + copy[k];
        s->u[3 + k] = s->params.accel.bias[k] + copy[3 + k];
    }
    memcpy(s->external, copy, sizeof copy);
    memcpy(s->work[0] + s->sys.n, s->u, sizeof s->u);
    memcpy(s->work[1] + s->sys.n, s->u, sizeof s->u);
}

const double *sins_stepper_states(const SinsStepper *s)
{
    return s->work[s->current];
}

void sins_stepper_set_states(SinsStepper *s, const double *z)
{
    memcpy(s->work[s->current], z, (size_t)s->sys.n * sizeof *z);
}

/* The cached discretisation for h, computed on first use (least recently used evicted). */
const SinsDiscretisation *sins_stepper_discretisation(SinsStepper *s, double h)
{
    int i, slot = 0;
    for (i = 0; i < SINS_CACHE_SIZE; ++i) {
        if (s->cache_used[i] != 0 && s->cache[i].step == h) {
            s->cache_used[i] = ++s->cache_clock;
            return &s->cache[i];
        }
        if (s->cache_used[i] < s->cache_used[slot]) {
            slot = i;
        }
    }
    s->cache_used[slot] = 0;
    if (sins_discretise(&s->sys, h, &s->cache[slot]) != 0) {
        return NULL;
    }
    ++s->cache_misses;
    s->cache_used[slot] = ++s->cache_clock;
    return &s->cache[slot];
}

int sins_stepper_step(SinsStepper *s, double h)
{
    const int n = s->sys.n;
    const SinsDiscretisation *d = sins_stepper_discretisation(s, rounded_step(s, h));
    double *v = s->work[s->current], *next = s->work[1 - s->current];
    int k;
    if (d == NULL) {
        return -1;
    }
    /* v = [z; u; n], the order of stepper.py's single product; the next z overwrites the
     * other vector's first SINS_PADDED entries, so its u is written again after */
    if (s->params.noise_enabled) {
        sins_normals_take(&s->normals, v + n + SINS_N_INPUTS, (unsigned)n);
        sins_kernel_sample(&d->sample, 1, v, next);
    } else {
        sins_kernel_sample(&d->sample, 0, v, next);
    }
    for (k = 0; k < SINS_N_INPUTS; ++k) {
        next[n + k] = s->u[k];
    }
    s->current = 1 - s->current;
    sins_covariance_step(&s->covariance, d);
    s->time += h;
    ++s->steps;
    return 0;
}

void sins_stepper_outputs(const SinsStepper *s, double out[SINS_N_OUTPUTS])
{
    const SinsSystem *sys = &s->sys;
    const double *z = s->work[s->current];
    int i, j, k;
    double total[SINS_N_INPUTS];
    for (i = 0; i < SINS_N_OUTPUTS; ++i) {
        out[i] = 0.0;
    }
    for (k = 0; k < 3; ++k) {
        const int att = sys->error_index[SINS_PHI_N + k];
        const int vel = sys->error_index[SINS_V_N + k];
        const int pos = sys->error_index[SINS_P_N + k];
        out[SINS_OUT_ATT_N + k] = att >= 0 ? z[att] : 0.0;
        out[SINS_OUT_ROLL + k] = att >= 0 ? -z[att] : 0.0; /* roll/pitch/heading = -phi */
        out[SINS_OUT_VEL_N + k] = vel >= 0 ? z[vel] : 0.0;
        out[SINS_OUT_POS_N + k] = pos >= 0 ? z[pos] : 0.0;
    }
    /* total sensor error: bias states (state order), then held inputs; white noise excluded */
    for (k = 0; k < SINS_N_INPUTS; ++k) {
        total[k] = 0.0;
    }
    for (j = 0; j < sys->n_bias; ++j) {
        const SinsBiasState *b = &sys->bias[j];
        total[3 * b->sensor + b->axis] += z[sys->n_error + j];
    }
    for (k = 0; k < SINS_N_INPUTS; ++k) {
        out[SINS_OUT_GYRO_X + k] = total[k] + s->u[k];
    }
    out[SINS_OUT_HORIZONTAL] = hypot(out[SINS_OUT_POS_N], out[SINS_OUT_POS_E]);
    for (i = 0; i < s->covariance.m; ++i) {
        out[s->sigma_output[i]] = sins_covariance_sigma(&s->covariance, i);
    }
}

void sins_stepper_covariance(SinsStepper *s, double *out)
{
    sins_covariance_matrix(&s->covariance, out);
}

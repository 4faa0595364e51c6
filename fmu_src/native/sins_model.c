/* F, B, Qc and the initial distribution of the SINS error model (see sins_model.h). */
#include "sins_model.h"

#include <math.h>
#include <string.h>

/* The 9 x 9 navigation block (model.navigation_matrix), before any state is dropped. */
static void navigation_matrix(const SinsParams *p, double f[81])
{
    const double g = p->earth.g, r = p->earth.radius;
    int k;
    memset(f, 0, 81 * sizeof *f);
#define F9(i, j) f[(i) * 9 + (j)]
    for (k = 0; k < 3; ++k) {
        F9(SINS_P_N + k, SINS_V_N + k) = 1.0;
    }
    if (p->mode == SINS_EARTH_RATE) {
        const double w = p->earth.rate;
        const double sl = sin(p->latitude), cl = cos(p->latitude);
        const double tl = sl / cl;
        F9(SINS_PHI_N, SINS_PHI_E) = -w * sl;
        F9(SINS_PHI_N, SINS_V_E) = 1.0 / r;
        F9(SINS_PHI_N, SINS_P_N) = -w * sl / r;
        F9(SINS_PHI_E, SINS_PHI_N) = w * sl;
        F9(SINS_PHI_E, SINS_PHI_D) = w * cl;
        F9(SINS_PHI_E, SINS_V_N) = -1.0 / r;
        F9(SINS_PHI_D, SINS_PHI_E) = -w * cl;
        F9(SINS_PHI_D, SINS_V_E) = -tl / r;
        F9(SINS_PHI_D, SINS_P_N) = -w * cl / r;
        F9(SINS_V_N, SINS_PHI_E) = g;
        F9(SINS_V_N, SINS_V_E) = -2.0 * w * sl;
        F9(SINS_V_E, SINS_PHI_N) = -g;
        F9(SINS_V_E, SINS_V_N) = 2.0 * w * sl;
        F9(SINS_V_E, SINS_V_D) = 2.0 * w * cl;
        F9(SINS_V_D, SINS_V_E) = -2.0 * w * cl;
    } else {
        F9(SINS_PHI_N, SINS_V_E) = 1.0 / r;
        F9(SINS_PHI_E, SINS_V_N) = -1.0 / r;
        F9(SINS_V_N, SINS_PHI_E) = g;
        F9(SINS_V_E, SINS_PHI_N) = -g;
    }
    if (p->vertical_channel == SINS_VERTICAL_INERTIAL) {
        F9(SINS_V_D, SINS_P_D) = 2.0 * g / r;
    }
#undef F9
}

/* The equations of one source (sensors.SOURCE_TABLE, the Python twin of each case):
 * 0 if the sensor has no such state, else 1 with b's decay rate, drive and initial sigma. */
static int source_state(int source, const SinsSensorParams *s, SinsBiasState *b)
{
    switch (source) {
    case SINS_SOURCE_TURN_ON_BIAS:
        b->initial_sigma = s->turn_on_bias_sigma;
        return s->turn_on_bias_sigma > 0.0;
    case SINS_SOURCE_MARKOV_BIAS:
        b->decay_rate = 1.0 / s->markov_bias_time;
        b->drive_density = s->markov_bias_sigma * sqrt(2.0 / s->markov_bias_time);
        b->initial_sigma = s->markov_bias_sigma;
        return s->markov_bias_sigma > 0.0;
    case SINS_SOURCE_RANDOM_WALK:
        b->drive_density = s->random_walk;
        return s->random_walk > 0.0;
    default:
        return 0;
    }
}

/* Append the bias states the parameters call for, in the documented order. */
static void sensor_states(const SinsParams *p, SinsSystem *sys)
{
    int source, sensor, axis;
    sys->n_bias = 0;
    for (source = 0; source < SINS_N_SOURCES; ++source) {
        for (sensor = 0; sensor < SINS_N_SENSORS; ++sensor) {
            const SinsSensorParams *s = sensor == 0 ? &p->gyro : &p->accel;
            SinsBiasState b;
            b.sensor = sensor;
            b.source = source;
            b.decay_rate = 0.0;
            b.drive_density = 0.0;
            b.initial_sigma = 0.0;
            if (!source_state(source, s, &b)) {
                continue;
            }
            for (axis = 0; axis < SINS_N_AXES; ++axis) {
                b.axis = axis;
                sys->bias[sys->n_bias++] = b;
            }
        }
    }
}

void sins_build_system(const SinsParams *p, SinsSystem *sys)
{
    double nav[81];
    int kept[SINS_N_ERROR];
    int i, j, k, n;
    const double *init[3];
    init[0] = p->init.attitude_error;
    init[1] = p->init.velocity_error;
    init[2] = p->init.position_error;
    memset(sys, 0, sizeof *sys);
    sys->n_error = 0;
    for (i = 0; i < SINS_N_ERROR; ++i) {
        const int dropped = p->vertical_channel == SINS_VERTICAL_AIDED &&
                            (i == SINS_V_D || i == SINS_P_D);
        sys->error_index[i] = dropped ? -1 : sys->n_error;
        if (!dropped) {
            kept[sys->n_error++] = i;
        }
    }
    sensor_states(p, sys);
    n = sys->n = sys->n_error + sys->n_bias;
    navigation_matrix(p, nav);
    for (i = 0; i < sys->n_error; ++i) {
        for (j = 0; j < sys->n_error; ++j) {
            sys->F[i * n + j] = nav[kept[i] * 9 + kept[j]];
        }
    }
    /* sensor errors enter phi with -1 (gyro) and dv with +1 (accelerometer) */
    for (k = 0; k < 2; ++k) {
        const double coupling = k == 0 ? -1.0 : 1.0;
        const double white_noise = k == 0 ? p->gyro.white_noise : p->accel.white_noise;
        int axis;
        for (axis = 0; axis < 3; ++axis) {
            const int row = sys->error_index[(k == 0 ? SINS_PHI_N : SINS_V_N) + axis];
            if (row < 0) {
                continue;
            }
            sys->B[row * SINS_N_INPUTS + 3 * k + axis] = coupling;
            if (white_noise > 0.0) {
                const double col = coupling * white_noise;
                sys->Qc[row * n + row] += col * col;
            }
        }
    }
    for (j = 0; j < sys->n_bias; ++j) {
        const SinsBiasState *b = &sys->bias[j];
        const int index = sys->n_error + j;
        const int row = sys->error_index[(b->sensor == 0 ? SINS_PHI_N : SINS_V_N) + b->axis];
        if (row >= 0) {
            sys->F[row * n + index] = b->sensor == 0 ? -1.0 : 1.0;
        }
        sys->F[index * n + index] = -b->decay_rate;
        sys->initial_sigma[index] = b->initial_sigma;
        if (b->drive_density > 0.0) {
            sys->Qc[index * n + index] += b->drive_density * b->drive_density;
        }
    }
    for (i = 0; i < sys->n_error; ++i) {
        sys->initial_mean[i] = init[kept[i] / 3][kept[i] % 3];
    }
}

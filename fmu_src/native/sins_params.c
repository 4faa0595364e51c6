/* Defaults and validation of the SINS parameters (see sins_params.h). */
#include "sins_params.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void sins_params_default(SinsParams *p)
{
    memset(p, 0, sizeof *p);
    p->mode = SINS_SCHULER;
    p->gyro.white = 8.727e-4; /* paper MEMS gyro, 0.05 deg/sqrt(s) */
    p->gyro.markov_bias_time = 100.0;
    p->accel.white = 1.1e-3; /* ADIS16003, 110 ug/sqrt(Hz) */
    p->accel.markov_bias_time = 100.0;
    p->g = 9.81;
    p->radius = 6371000.0;
    p->earth_rate = 7.292115e-5;
    p->latitude = 0.9599;
    p->vertical_channel = SINS_VERTICAL_INTEGRATE;
    p->seed = 1;
    p->noise_enabled = 1;
}

void sins_format_double(double value, char *buf, size_t size)
{
    int precision;
    if (buf == NULL || size == 0) {
        return;
    }
    if (isnan(value)) {
        snprintf(buf, size, "nan");
        return;
    }
    if (isinf(value)) {
        snprintf(buf, size, value > 0 ? "inf" : "-inf");
        return;
    }
    /* shortest %g text that reads back to the same double, as Python's repr */
    for (precision = 1; precision <= 17; ++precision) {
        snprintf(buf, size, "%.*g", precision, value);
        if (strtod(buf, NULL) == value) {
            break;
        }
    }
    if (strpbrk(buf, ".e") == NULL && strlen(buf) + 3 <= size) {
        strcat(buf, ".0");
    }
}

static int finite_check(const char *name, double v, const char *unit, char *msg, size_t size)
{
    char text[40];
    if (isfinite(v)) {
        return 0;
    }
    sins_format_double(v, text, sizeof text);
    snprintf(msg, size, "%s must be a finite number [%s], got %s", name, unit, text);
    return -1;
}

static int non_negative(const char *name, double v, const char *unit, char *msg, size_t size)
{
    char text[40];
    if (finite_check(name, v, unit, msg, size) != 0) {
        return -1;
    }
    if (v >= 0.0) {
        return 0;
    }
    sins_format_double(v, text, sizeof text);
    snprintf(msg, size, "%s must be >= 0 [%s] (finite), got %s", name, unit, text);
    return -1;
}

static int positive(const char *name, double v, const char *unit, char *msg, size_t size)
{
    char text[40];
    if (finite_check(name, v, unit, msg, size) != 0) {
        return -1;
    }
    if (v > 0.0) {
        return 0;
    }
    sins_format_double(v, text, sizeof text);
    snprintf(msg, size, "%s must be > 0 [%s] (finite), got %s", name, unit, text);
    return -1;
}

static int sensor_check(const char *sensor, const SinsSensorParams *s, int is_gyro, char *msg,
                        size_t size)
{
    const char *white = is_gyro ? "arw" : "vrw";
    const char *white_unit = is_gyro ? "rad/s0.5" : "m/s1.5";
    const char *rate_unit = is_gyro ? "rad/s" : "m/s2";
    const char *rw = is_gyro ? "rate_random_walk" : "random_walk";
    const char *rw_unit = is_gyro ? "rad/s1.5" : "m/s2.5";
    static const char *const axes[3] = {"x", "y", "z"};
    char name[64];
    int k;
    snprintf(name, sizeof name, "%s.%s", sensor, white);
    if (non_negative(name, s->white, white_unit, msg, size) != 0) {
        return -1;
    }
    snprintf(name, sizeof name, "%s.turn_on_bias_sigma", sensor);
    if (non_negative(name, s->turn_on_bias_sigma, rate_unit, msg, size) != 0) {
        return -1;
    }
    snprintf(name, sizeof name, "%s.markov_bias_sigma", sensor);
    if (non_negative(name, s->markov_bias_sigma, rate_unit, msg, size) != 0) {
        return -1;
    }
    snprintf(name, sizeof name, "%s.markov_bias_time", sensor);
    if (positive(name, s->markov_bias_time, "s", msg, size) != 0) {
        return -1;
    }
    snprintf(name, sizeof name, "%s.%s", sensor, rw);
    if (non_negative(name, s->random_walk, rw_unit, msg, size) != 0) {
        return -1;
    }
    for (k = 0; k < 3; ++k) {
        snprintf(name, sizeof name, "%s.bias.%s", sensor, axes[k]);
        if (finite_check(name, s->bias[k], rate_unit, msg, size) != 0) {
            return -1;
        }
    }
    return 0;
}

int sins_params_validate(const SinsParams *p, char *msg, size_t size)
{
    static const char *const kinds[3] = {"attitude_error", "velocity_error", "position_error"};
    static const char *const units[3] = {"rad", "m/s", "m"};
    static const char *const ned[3] = {"north", "east", "down"};
    const double *init[3];
    const double limit = 3.141592653589793 / 2.0; /* math.pi / 2 */
    char name[64], text[40];
    int i, k;
    init[0] = p->init_attitude;
    init[1] = p->init_velocity;
    init[2] = p->init_position;
    if (p->mode != SINS_SCHULER && p->mode != SINS_EARTH_RATE) {
        snprintf(msg, size, "mode must be one of 1 = schuler, 2 = earth_rate; got %d", p->mode);
        return -1;
    }
    if (p->vertical_channel < 0 || p->vertical_channel > 2) {
        snprintf(msg, size,
                 "vertical_channel must be one of 0 = integrate, 1 = inertial, 2 = aided; "
                 "got %d",
                 p->vertical_channel);
        return -1;
    }
    if (sensor_check("gyro", &p->gyro, 1, msg, size) != 0 ||
        sensor_check("accel", &p->accel, 0, msg, size) != 0) {
        return -1;
    }
    for (i = 0; i < 3; ++i) {
        for (k = 0; k < 3; ++k) {
            snprintf(name, sizeof name, "init.%s.%s", kinds[i], ned[k]);
            if (finite_check(name, init[i][k], units[i], msg, size) != 0) {
                return -1;
            }
        }
    }
    if (positive("earth.g", p->g, "m/s2", msg, size) != 0 ||
        positive("earth.radius", p->radius, "m", msg, size) != 0 ||
        non_negative("earth.rate", p->earth_rate, "rad/s", msg, size) != 0 ||
        finite_check("latitude", p->latitude, "rad", msg, size) != 0) {
        return -1;
    }
    sins_format_double(p->latitude, text, sizeof text);
    if (p->mode == SINS_EARTH_RATE && !(fabs(p->latitude) < limit)) {
        snprintf(msg, size,
                 "latitude must satisfy |latitude| < pi/2 rad (90 deg) in earth_rate mode, "
                 "got %s",
                 text);
        return -1;
    }
    if (fabs(p->latitude) > limit) {
        snprintf(msg, size, "latitude must satisfy |latitude| <= pi/2 rad, got %s", text);
        return -1;
    }
    if (p->seed < 0) {
        snprintf(msg, size, "seed must be an integer in 0 .. %d, got %d", SINS_SEED_MAX,
                 p->seed);
        return -1;
    }
    if (p->noise_enabled != 0 && p->noise_enabled != 1) {
        snprintf(msg, size, "noise_enabled must be a Boolean, got %d", p->noise_enabled);
        return -1;
    }
    return 0;
}

/* Continuous-time SINS error model dz/dt = F z + B u + G w (DESIGN 3.1-3.3), a port of
 * fmu_src/sinsfmu/model.py and sensors.py.
 *
 * State order (also the order of the per-step normal draws, DESIGN 3.5):
 *  1. attitude error phi [rad] N E D;
 *  2. velocity error [m/s] N E D (D dropped when vertical_channel = 2, aided);
 *  3. position error [m] N E D (D dropped when vertical_channel = 2);
 *  4. sensor bias states, present only when their parameter is > 0, per source of
 *     sensors.SOURCE_TABLE (SINS_SOURCE_*: turn-on biases, Gauss-Markov biases, random
 *     walks), each gyro x y z then accelerometer x y z. Gyro states in rad/s,
 *     accelerometer states in m/s^2.
 * u = (gyro x y z [rad/s], accel x y z [m/s^2]); w is unit white noise and, because every
 * column of G drives one state, Qc = G G^T is diagonal. Signs: dphi/dt = ... - eps,
 * ddv/dt = ... + da. */
#ifndef SINS_MODEL_H
#define SINS_MODEL_H

#include "sins_params.h"

#define SINS_N_ERROR 9
#define SINS_N_INPUTS 6
#define SINS_MAX_BIAS (SINS_N_SOURCES * SINS_N_SENSORS * SINS_N_AXES) /* sins_interface.h */
#define SINS_MAX_STATES (SINS_N_ERROR + SINS_MAX_BIAS)

/* Indices of the nine navigation errors before any is dropped. */
enum {
    SINS_PHI_N, SINS_PHI_E, SINS_PHI_D,
    SINS_V_N, SINS_V_E, SINS_V_D,
    SINS_P_N, SINS_P_E, SINS_P_D
};

/* One stochastic bias state (sensors.SensorState). */
typedef struct {
    int sensor;           /* 0 gyro, 1 accelerometer */
    int source;           /* SINS_SOURCE_* */
    int axis;             /* 0, 1, 2 = x, y, z */
    double decay_rate;    /* 1/tau of a Gauss-Markov state, else 0 [1/s] */
    double drive_density; /* density of its driving white noise [unit/s^0.5] */
    double initial_sigma; /* 1-sigma at t = 0 [unit] */
} SinsBiasState;

/* The model for one parameter set; matrices row-major with stride n. */
typedef struct {
    int n;                            /* number of states */
    int n_error;                      /* navigation states kept (9, or 7 when aided) */
    int error_index[SINS_N_ERROR];    /* index in z of each of the 9 errors, or -1 */
    int n_bias;                       /* bias states, at z[n_error ..] */
    SinsBiasState bias[SINS_MAX_BIAS];
    double F[SINS_MAX_STATES * SINS_MAX_STATES];
    double B[SINS_MAX_STATES * SINS_N_INPUTS]; /* stride SINS_N_INPUTS */
    double Qc[SINS_MAX_STATES * SINS_MAX_STATES]; /* G G^T [unit^2/s] */
    double initial_mean[SINS_MAX_STATES];
    double initial_sigma[SINS_MAX_STATES];
} SinsSystem;

/* Build the system of already validated parameters (see sins_params_validate). */
void sins_build_system(const SinsParams *p, SinsSystem *sys);

#endif

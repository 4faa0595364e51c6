/* The complete state of one FMU instance and its serialized form (FMI get/set/serialize
 * FMU state).
 *
 * Serialized layout, version 3 (version 2 had blocks of 64 steps); all integers unsigned
 * little-endian, all doubles IEEE 754 binary64 little-endian:
 *   offset  size  field
 *   0       16    magic "SinsErrorsNative" (no terminator)
 *   16      4     version = 3
 *   20      4     total size in bytes = 472 + 8 (n + n^2)
 *   24      4     phase: the life-cycle code of sins_instance.h, 1 .. 4
 *   28      4     n: number of model states, 0 when there is no run (not initialised or
 *                 parameters rejected)
 *   32      16    Integer/Boolean parameters as int32: mode, vertical_channel, seed,
 *                 noise_enabled
 *   48      232   the 29 Real parameters, value references 1 .. 29 in order
 *   280     96    the 12 inputs, value references 33 .. 44 in order
 *   376     8     time [s]
 *   384     8     steps taken (uint64)
 *   392     8     position of the normal stream (uint64)
 *   400     48    external sensor errors last applied to the run: gyro x y z [rad/s],
 *                 accel x y z [m/s^2] (bias + noise input, as of the last doStep)
 *   448     8     step size of the running covariance block [s], 0 for none
 *   456     8     step size of the last step [s], 0 for none
 *   464     8     steps taken in the running block (uint64, 0 .. SINS_BLOCK = 128)
 *   472     8n    z, the model states (sins_model.h order)
 *   472+8n  8n^2  origin P0 of the running block (P itself when none runs), row-major;
 *                 with the three fields above it fixes every later P (sins_covariance.h)
 * A blob is rejected (nothing changes) when its magic, version, size or phase is wrong, a
 * value is not finite, the block fields are inconsistent, its parameters are invalid while
 * it holds a run, or n does not match the model its parameters define. Restoring executes
 * nothing from the bytes. */
#ifndef SINS_STATE_H
#define SINS_STATE_H

#include <stddef.h>
#include <stdint.h>

#include "sins_core.h"
#include "sins_variables.h"

#define SINS_STATE_VERSION 3u
/* SINS_STATE_HEADER and the SINS_STATE_AT_* offsets of the fields above: sins_interface.h */

typedef struct {
    uint32_t phase;
    SinsParams params;
    double inputs[SINS_N_INPUT_VARS];
    int has_run; /* run is valid: initialised with valid parameters */
    SinsStepper run;
} SinsModel;

/* Size in bytes of the serialized state of m. */
size_t sins_state_size(const SinsModel *m);

/* Serialize m into buf, which holds sins_state_size(m) bytes. */
void sins_state_write(const SinsModel *m, unsigned char *buf);

/* Check the layout of a blob (magic, version, sizes, finite values) without restoring it.
 * Returns 0, or -1 with the reason in msg. */
int sins_state_check(const unsigned char *buf, size_t size, char *msg, size_t msg_size);

/* Restore m from buf (size bytes). Returns 0; or -1 (-2 out of memory) with the reason
 * in msg and m unchanged. */
int sins_state_read(SinsModel *m, const unsigned char *buf, size_t size, char *msg,
                    size_t msg_size);

#endif

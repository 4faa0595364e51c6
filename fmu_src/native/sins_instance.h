/* One FMU instance independent of the FMI version: life cycle, variables by value
 * reference, the error policy and FMU states. fmi2_sinserrors.c (and fmi3_sinserrors.c)
 * are thin faces on it that translate statuses and pass messages to their logger.
 *
 * Error policy (the Python FMU's, see sinserrors_slave.py): a bad parameter, or a
 * non-finite input start value, is reported when initialisation ends but does not fail it
 * (SINS_LOGGED: log as an error, return OK; libcosim 0.11 aborts its whole process when
 * exitInitializationMode fails); every doStep then fails with that message. A non-finite
 * input or a step size h <= 0 fails the step with a message naming it; the state and the
 * outputs are unchanged. */
#ifndef SINS_INSTANCE_H
#define SINS_INSTANCE_H

#include <stddef.h>

#include "sins_state.h"

enum { SINS_OK = 0, SINS_LOGGED = 1, SINS_ERROR = -1 };
enum {
    SINS_PHASE_INSTANTIATED = 1,
    SINS_PHASE_INITIALIZATION = 2,
    SINS_PHASE_STEP = 3,
    SINS_PHASE_TERMINATED = 4
};

typedef struct {
    SinsModel model;
    char init_error[512]; /* non-empty: the run was rejected at exitInitializationMode */
    char message[1024];   /* the message of the last SINS_LOGGED or SINS_ERROR */
    double outputs[SINS_N_OUTPUTS];
} SinsInstance;

/* Defaults, no run, phase instantiated (also what reset does; the memory of a run is
 * kept for the next). inst is zeroed memory or an instance set up before. */
void sins_instance_init(SinsInstance *inst);
/* Release the memory of the run (before the instance itself is freed). */
void sins_instance_release(SinsInstance *inst);
void sins_instance_enter_initialization(SinsInstance *inst);
/* SINS_OK, or SINS_LOGGED with the reason the run is rejected in inst->message. */
int sins_instance_exit_initialization(SinsInstance *inst);
void sins_instance_terminate(SinsInstance *inst);

/* Variables by value reference (sins_variables.h); SINS_ERROR with a message for a wrong
 * reference or type, or a fixed parameter set after initialisation. */
int sins_instance_get_real(SinsInstance *inst, unsigned vr, double *value);
int sins_instance_set_real(SinsInstance *inst, unsigned vr, double value);
int sins_instance_get_integer(SinsInstance *inst, unsigned vr, int *value);
int sins_instance_set_integer(SinsInstance *inst, unsigned vr, int value);
int sins_instance_get_boolean(SinsInstance *inst, unsigned vr, int *value);
int sins_instance_set_boolean(SinsInstance *inst, unsigned vr, int value);

/* One communication step from t [s] of size h [s]: SINS_OK or SINS_ERROR (message). */
int sins_instance_do_step(SinsInstance *inst, double t, double h);

/* A malloc'd serialized state (sins_state.h layout) in *bytes, *size; SINS_ERROR if out
 * of memory. */
int sins_instance_save(SinsInstance *inst, unsigned char **bytes, size_t *size);
/* Restore a serialized state; SINS_ERROR (message, nothing changed) if it is rejected. */
int sins_instance_restore(SinsInstance *inst, const unsigned char *bytes, size_t size);

#endif

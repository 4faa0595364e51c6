/* FMI-version-independent instance logic (see sins_instance.h). */
#include "sins_instance.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void sins_instance_init(SinsInstance *inst)
{
    sins_params_default(&inst->model.params);
    memset(inst->model.inputs, 0, sizeof inst->model.inputs);
    inst->model.has_run = 0;
    inst->model.phase = SINS_PHASE_INSTANTIATED;
    inst->init_error[0] = '\0';
    inst->message[0] = '\0';
    memset(inst->outputs, 0, sizeof inst->outputs);
}

void sins_instance_release(SinsInstance *inst)
{
    sins_stepper_release(&inst->model.run);
    inst->model.has_run = 0;
}

void sins_instance_enter_initialization(SinsInstance *inst)
{
    inst->model.phase = SINS_PHASE_INITIALIZATION;
}

void sins_instance_terminate(SinsInstance *inst) { inst->model.phase = SINS_PHASE_TERMINATED; }

/* Index of the first non-finite input, or -1. */
static int bad_input(const SinsInstance *inst)
{
    int k;
    for (k = 0; k < SINS_N_INPUT_VARS; ++k) {
        if (!isfinite(inst->model.inputs[k])) {
            return k;
        }
    }
    return -1;
}

static void input_message(const SinsInstance *inst, int k, char *buf, size_t size)
{
    char text[40];
    sins_format_double(inst->model.inputs[k], text, sizeof text);
    snprintf(buf, size, "input %s = %s: inputs must be finite",
             sins_variable_name(SINS_VR_FIRST_INPUT + (unsigned)k), text);
}

/* External sensor errors: each input adds to its sensor error (variables.external_errors);
 * -0.0 is the exact additive identity, so one input passes through unchanged. */
static void external_inputs(const SinsInstance *inst, double ext[SINS_N_INPUTS])
{
    int k;
    for (k = 0; k < SINS_N_INPUTS; ++k) {
        ext[k] = -0.0;
    }
    for (k = 0; k < SINS_N_INPUT_VARS; ++k) {
        ext[sins_input_target[k]] += inst->model.inputs[k];
    }
}

static void refresh_outputs(SinsInstance *inst)
{
    if (inst->model.has_run) {
        sins_stepper_outputs(&inst->model.run, inst->outputs);
    } else {
        memset(inst->outputs, 0, sizeof inst->outputs);
    }
}

/* Why the current parameters and inputs allow no run (into why), or 0 if they do. */
static int rejection(const SinsInstance *inst, char *why, size_t size)
{
    char text[400];
    int k;
    if (sins_params_validate(&inst->model.params, text, sizeof text) != 0) {
        snprintf(why, size, "invalid parameter: %s", text);
        return -1;
    }
    k = bad_input(inst);
    if (k >= 0) {
        input_message(inst, k, text, sizeof text);
        snprintf(why, size, "invalid parameter: %s", text);
        return -1;
    }
    return 0;
}

int sins_instance_exit_initialization(SinsInstance *inst)
{
    inst->model.phase = SINS_PHASE_STEP;
    inst->model.has_run = 0;
    inst->init_error[0] = '\0';
    if (rejection(inst, inst->init_error, sizeof inst->init_error) == 0) {
        double ext[SINS_N_INPUTS];
        if (sins_stepper_init(&inst->model.run, &inst->model.params) != 0) {
            snprintf(inst->init_error, sizeof inst->init_error, "out of memory for the run");
        } else {
            external_inputs(inst, ext);
            sins_stepper_set_external(&inst->model.run, ext);
            inst->model.has_run = 1;
        }
    }
    refresh_outputs(inst);
    if (inst->init_error[0] == '\0') {
        return SINS_OK;
    }
    snprintf(inst->message, sizeof inst->message, "exitInitializationMode: %s; doStep will fail",
             inst->init_error);
    return SINS_LOGGED;
}

static int fail(SinsInstance *inst, const char *text)
{
    snprintf(inst->message, sizeof inst->message, "%s", text);
    return SINS_ERROR;
}

static int no_variable(SinsInstance *inst, const char *kind, unsigned vr)
{
    snprintf(inst->message, sizeof inst->message,
             "value reference %u is not a %s variable of SinsErrors", vr, kind);
    return SINS_ERROR;
}

/* Parameters are fixed: settable only before initialisation ends. */
static int parameter_settable(SinsInstance *inst, unsigned vr)
{
    if (inst->model.phase == SINS_PHASE_INSTANTIATED ||
        inst->model.phase == SINS_PHASE_INITIALIZATION) {
        return SINS_OK;
    }
    snprintf(inst->message, sizeof inst->message,
             "%s is a fixed parameter: set it before exitInitializationMode",
             sins_variable_name(vr));
    return SINS_ERROR;
}

int sins_instance_get_real(SinsInstance *inst, unsigned vr, double *value)
{
    const double *param = sins_real_parameter(&inst->model.params, vr);
    if (param != NULL) {
        *value = *param;
    } else if (vr >= SINS_VR_FIRST_INPUT && vr < SINS_VR_FIRST_OUTPUT) {
        *value = inst->model.inputs[vr - SINS_VR_FIRST_INPUT];
    } else if (vr >= SINS_VR_FIRST_OUTPUT && vr < SINS_N_VARIABLES) {
        *value = inst->outputs[vr - SINS_VR_FIRST_OUTPUT];
    } else {
        return no_variable(inst, "Real", vr);
    }
    return SINS_OK;
}

int sins_instance_set_real(SinsInstance *inst, unsigned vr, double value)
{
    double *param = sins_real_parameter(&inst->model.params, vr);
    if (param != NULL) {
        if (parameter_settable(inst, vr) != SINS_OK) {
            return SINS_ERROR;
        }
        *param = value; /* validated when initialisation ends */
    } else if (vr >= SINS_VR_FIRST_INPUT && vr < SINS_VR_FIRST_OUTPUT) {
        inst->model.inputs[vr - SINS_VR_FIRST_INPUT] = value; /* checked at doStep */
    } else if (vr >= SINS_VR_FIRST_OUTPUT && vr < SINS_N_VARIABLES) {
        snprintf(inst->message, sizeof inst->message, "%s is an output: it cannot be set",
                 sins_variable_name(vr));
        return SINS_ERROR;
    } else {
        return no_variable(inst, "Real", vr);
    }
    return SINS_OK;
}

static int *integer_variable(SinsInstance *inst, unsigned vr)
{
    return sins_int_parameter(&inst->model.params, vr, SINS_INTEGER);
}

int sins_instance_get_integer(SinsInstance *inst, unsigned vr, int *value)
{
    const int *v = integer_variable(inst, vr);
    if (v == NULL) {
        return no_variable(inst, "Integer", vr);
    }
    *value = *v;
    return SINS_OK;
}

int sins_instance_set_integer(SinsInstance *inst, unsigned vr, int value)
{
    int *v = integer_variable(inst, vr);
    if (v == NULL) {
        return no_variable(inst, "Integer", vr);
    }
    if (parameter_settable(inst, vr) != SINS_OK) {
        return SINS_ERROR;
    }
    *v = value;
    return SINS_OK;
}

int sins_instance_get_boolean(SinsInstance *inst, unsigned vr, int *value)
{
    const int *v = sins_int_parameter(&inst->model.params, vr, SINS_BOOLEAN);
    if (v == NULL) {
        return no_variable(inst, "Boolean", vr);
    }
    *value = *v;
    return SINS_OK;
}

int sins_instance_set_boolean(SinsInstance *inst, unsigned vr, int value)
{
    int *v = sins_int_parameter(&inst->model.params, vr, SINS_BOOLEAN);
    if (v == NULL) {
        return no_variable(inst, "Boolean", vr);
    }
    if (parameter_settable(inst, vr) != SINS_OK) {
        return SINS_ERROR;
    }
    *v = value ? 1 : 0;
    return SINS_OK;
}

/* "doStep at t = <t> s failed: <why>" into inst->message; returns SINS_ERROR. The time is
 * formatted here only: its shortest round-trip text costs more than a model step. */
static int step_failed(SinsInstance *inst, double t, const char *why)
{
    char at[40];
    sins_format_double(t, at, sizeof at);
    snprintf(inst->message, sizeof inst->message, "doStep at t = %s s failed: %s", at, why);
    return SINS_ERROR;
}

int sins_instance_do_step(SinsInstance *inst, double t, double h)
{
    char why[400], text[40];
    double ext[SINS_N_INPUTS];
    int k;
    if (inst->model.phase != SINS_PHASE_STEP || !inst->model.has_run) {
        return step_failed(inst, t,
                           inst->init_error[0] != '\0' ? inst->init_error
                                                        : "doStep called before initialisation");
    }
    k = bad_input(inst);
    if (k >= 0) {
        input_message(inst, k, why, sizeof why);
        return step_failed(inst, t, why);
    }
    if (!(h > 0.0 && isfinite(h))) {
        sins_format_double(h, text, sizeof text);
        snprintf(why, sizeof why, "communication step size must be finite and > 0 s, got %s",
                 text);
        return step_failed(inst, t, why);
    }
    external_inputs(inst, ext);
    sins_stepper_set_external(&inst->model.run, ext);
    if (sins_stepper_step(&inst->model.run, h) != 0) {
        return step_failed(inst, t, "the discretisation failed (out of memory)");
    }
    sins_stepper_outputs(&inst->model.run, inst->outputs);
    return SINS_OK;
}

int sins_instance_save(SinsInstance *inst, unsigned char **bytes, size_t *size)
{
    *size = sins_state_size(&inst->model);
    *bytes = malloc(*size);
    if (*bytes == NULL) {
        return fail(inst, "getFMUstate: out of memory");
    }
    sins_state_write(&inst->model, *bytes);
    return SINS_OK;
}

int sins_instance_restore(SinsInstance *inst, const unsigned char *bytes, size_t size)
{
    char why[400];
    if (sins_state_read(&inst->model, bytes, size, why, sizeof why) != 0) {
        snprintf(inst->message, sizeof inst->message, "setFMUstate: rejected state: %s", why);
        return SINS_ERROR;
    }
    /* a state without a run after initialisation: the reason is derived again */
    inst->init_error[0] = '\0';
    if (inst->model.phase >= SINS_PHASE_STEP && !inst->model.has_run &&
        rejection(inst, inst->init_error, sizeof inst->init_error) == 0) {
        snprintf(inst->init_error, sizeof inst->init_error, "no run in the restored state");
    }
    refresh_outputs(inst);
    return SINS_OK;
}

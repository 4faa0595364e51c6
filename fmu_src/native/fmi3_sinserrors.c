/* FMI 3.0 co-simulation face of the native SinsErrors FMU.
 *
 * The variables and value references of the FMI 2.0 FMU (mode, vertical_channel and seed
 * are Int32, noise_enabled Boolean, all others Float64), plus the independent variable
 * time (value reference 73); the same error policy (sins_instance.h): a bad parameter is
 * logged in fmi3ExitInitializationMode, which returns fmi3OK, and every fmi3DoStep then
 * fails; a NaN/Inf input or h <= 0 fails fmi3DoStep with a message, state unchanged.
 * FMU states: the layout of sins_state.h (the same bytes as the FMI 2.0 FMU). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3_face.h"

/* The FMI 3.0 instantiation token, SINS_FMI3_TOKEN, is generated from the interface
 * (sins_interface.h); the build copies it into modelDescription.xml. */

typedef struct {
    size_t size;
    unsigned char *bytes;
} StateBlob;

static void log_text(Fmi3Instance *inst, fmi3Status status, const char *category,
                     const char *text)
{
    if (inst->log != NULL && (status != fmi3OK || inst->logging_on)) {
        inst->log(inst->env, status, category, text); /* FMI 3.0: a plain string */
    }
}

static fmi3Status error(Fmi3Instance *inst, const char *function, const char *detail)
{
    char text[1200];
    snprintf(text, sizeof text, "%s: %s", function, detail);
    log_text(inst, fmi3Error, "logStatusError", text);
    return fmi3Error;
}

static fmi3Status status_of(Fmi3Instance *inst, int result)
{
    if (result != SINS_OK) {
        log_text(inst, fmi3Error, "logStatusError", inst->core.message);
    }
    return result == SINS_ERROR ? fmi3Error : fmi3OK;
}

fmi3Status sins_fmi3_unsupported(fmi3Instance instance, const char *function, size_t count,
                                 const char *why)
{
    if (instance == NULL) {
        return fmi3Error;
    }
    return count == 0 ? fmi3OK : error((Fmi3Instance *)instance, function, why);
}

const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[])
{
    (void)nCategories;
    (void)categories;
    if (instance == NULL) {
        return fmi3Error;
    }
    ((Fmi3Instance *)instance)->logging_on = loggingOn ? 1 : 0;
    return fmi3OK;
}

fmi3Instance fmi3InstantiateCoSimulation(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
    fmi3Boolean earlyReturnAllowed, const fmi3ValueReference requiredIntermediateVariables[],
    size_t nRequiredIntermediateVariables, fmi3InstanceEnvironment instanceEnvironment,
    fmi3LogMessageCallback logMessage, fmi3IntermediateUpdateCallback intermediateUpdate)
{
    Fmi3Instance *inst;
    (void)instanceName;
    (void)resourcePath;
    (void)visible;
    (void)earlyReturnAllowed;
    (void)requiredIntermediateVariables;
    (void)nRequiredIntermediateVariables;
    (void)intermediateUpdate;
    if (instantiationToken == NULL || strcmp(instantiationToken, SINS_FMI3_TOKEN) != 0 ||
        eventModeUsed) {
        if (logMessage != NULL) {
            logMessage(instanceEnvironment, fmi3Error, "logStatusError",
                       eventModeUsed ? "fmi3InstantiateCoSimulation: SinsErrors has no event mode"
                                     : "fmi3InstantiateCoSimulation: the instantiation token "
                                       "does not match this binary (modelDescription.xml)");
        }
        return NULL;
    }
    inst = sins_alloc(sizeof *inst);
    if (inst == NULL) {
        return NULL;
    }
    inst->log = logMessage;
    inst->env = instanceEnvironment;
    inst->logging_on = loggingOn ? 1 : 0;
    sins_instance_init(&inst->core);
    return inst;
}

void fmi3FreeInstance(fmi3Instance instance)
{
    if (instance != NULL) {
        sins_instance_release(&((Fmi3Instance *)instance)->core);
        sins_release(instance);
    }
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined,
                                       fmi3Float64 tolerance, fmi3Float64 startTime,
                                       fmi3Boolean stopTimeDefined, fmi3Float64 stopTime)
{
    /* the model's time is the time since the start of the run */
    (void)toleranceDefined;
    (void)tolerance;
    (void)startTime;
    (void)stopTimeDefined;
    (void)stopTime;
    if (instance == NULL) {
        return fmi3Error;
    }
    sins_instance_enter_initialization(&((Fmi3Instance *)instance)->core);
    return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance)
{
    Fmi3Instance *inst = (Fmi3Instance *)instance;
    if (inst == NULL) {
        return fmi3Error;
    }
    return status_of(inst, sins_instance_exit_initialization(&inst->core));
}

fmi3Status fmi3EnterStepMode(fmi3Instance instance)
{
    return instance != NULL ? fmi3OK : fmi3Error; /* exitInitializationMode entered it */
}

fmi3Status fmi3Terminate(fmi3Instance instance)
{
    if (instance == NULL) {
        return fmi3Error;
    }
    sins_instance_terminate(&((Fmi3Instance *)instance)->core);
    return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance instance)
{
    if (instance == NULL) {
        return fmi3Error;
    }
    sins_instance_init(&((Fmi3Instance *)instance)->core);
    return fmi3OK;
}

#define CHECK_ARRAYS(inst, vr, nvr, values, nValues)                                           \
    if ((inst) == NULL || ((nvr) > 0 && ((vr) == NULL || (values) == NULL)) ||                \
        (nValues) < (nvr)) {                                                                   \
        return fmi3Error;                                                                      \
    }

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, fmi3Float64 values[], size_t nValues)
{
    Fmi3Instance *inst = (Fmi3Instance *)instance;
    size_t i;
    CHECK_ARRAYS(inst, valueReferences, nValueReferences, values, nValues)
    for (i = 0; i < nValueReferences; ++i) {
        if (valueReferences[i] == SINS_VR_TIME) {
            values[i] = inst->core.model.has_run ? inst->core.model.run.time : 0.0;
        } else if (sins_instance_get_real(&inst->core, valueReferences[i], &values[i]) !=
                   SINS_OK) {
            return status_of(inst, SINS_ERROR);
        }
    }
    return fmi3OK;
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, const fmi3Float64 values[], size_t nValues)
{
    Fmi3Instance *inst = (Fmi3Instance *)instance;
    size_t i;
    CHECK_ARRAYS(inst, valueReferences, nValueReferences, values, nValues)
    for (i = 0; i < nValueReferences; ++i) {
        if (sins_instance_set_real(&inst->core, valueReferences[i], values[i]) != SINS_OK) {
            return status_of(inst, SINS_ERROR);
        }
    }
    return fmi3OK;
}

fmi3Status fmi3GetInt32(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, fmi3Int32 values[], size_t nValues)
{
    Fmi3Instance *inst = (Fmi3Instance *)instance;
    size_t i;
    CHECK_ARRAYS(inst, valueReferences, nValueReferences, values, nValues)
    for (i = 0; i < nValueReferences; ++i) {
        int v;
        if (sins_instance_get_integer(&inst->core, valueReferences[i], &v) != SINS_OK) {
            return status_of(inst, SINS_ERROR);
        }
        values[i] = v;
    }
    return fmi3OK;
}

fmi3Status fmi3SetInt32(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, const fmi3Int32 values[], size_t nValues)
{
    Fmi3Instance *inst = (Fmi3Instance *)instance;
    size_t i;
    CHECK_ARRAYS(inst, valueReferences, nValueReferences, values, nValues)
    for (i = 0; i < nValueReferences; ++i) {
        if (sins_instance_set_integer(&inst->core, valueReferences[i], values[i]) != SINS_OK) {
            return status_of(inst, SINS_ERROR);
        }
    }
    return fmi3OK;
}

fmi3Status fmi3GetBoolean(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, fmi3Boolean values[], size_t nValues)
{
    Fmi3Instance *inst = (Fmi3Instance *)instance;
    size_t i;
    CHECK_ARRAYS(inst, valueReferences, nValueReferences, values, nValues)
    for (i = 0; i < nValueReferences; ++i) {
        int v;
        if (sins_instance_get_boolean(&inst->core, valueReferences[i], &v) != SINS_OK) {
            return status_of(inst, SINS_ERROR);
        }
        values[i] = v ? fmi3True : fmi3False;
    }
    return fmi3OK;
}

fmi3Status fmi3SetBoolean(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, const fmi3Boolean values[], size_t nValues)
{
    Fmi3Instance *inst = (Fmi3Instance *)instance;
    size_t i;
    CHECK_ARRAYS(inst, valueReferences, nValueReferences, values, nValues)
    for (i = 0; i < nValueReferences; ++i) {
        if (sins_instance_set_boolean(&inst->core, valueReferences[i], values[i] ? 1 : 0) !=
            SINS_OK) {
            return status_of(inst, SINS_ERROR);
        }
    }
    return fmi3OK;
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
                      fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime)
{
    Fmi3Instance *inst = (Fmi3Instance *)instance;
    fmi3Status status;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (inst == NULL) {
        return fmi3Error;
    }
    status = status_of(inst, sins_instance_do_step(&inst->core, currentCommunicationPoint,
                                                   communicationStepSize));
    if (eventHandlingNeeded != NULL) {
        *eventHandlingNeeded = fmi3False;
    }
    if (terminateSimulation != NULL) {
        *terminateSimulation = fmi3False;
    }
    if (earlyReturn != NULL) {
        *earlyReturn = fmi3False;
    }
    if (lastSuccessfulTime != NULL) {
        *lastSuccessfulTime = status == fmi3OK ? currentCommunicationPoint + communicationStepSize
                                               : currentCommunicationPoint;
    }
    return status;
}

/* -- FMU state ------------------------------------------------------------------------------ */
fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    Fmi3Instance *inst = (Fmi3Instance *)instance;
    StateBlob *blob;
    if (inst == NULL || FMUState == NULL) {
        return fmi3Error;
    }
    blob = (StateBlob *)*FMUState; /* an earlier state is overwritten in place */
    if (blob == NULL && (blob = calloc(1, sizeof *blob)) == NULL) {
        return error(inst, "fmi3GetFMUState", "out of memory");
    }
    free(blob->bytes);
    blob->bytes = NULL;
    if (sins_instance_save(&inst->core, &blob->bytes, &blob->size) != SINS_OK) {
        free(blob);
        *FMUState = NULL;
        return status_of(inst, SINS_ERROR);
    }
    *FMUState = blob;
    return fmi3OK;
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState)
{
    Fmi3Instance *inst = (Fmi3Instance *)instance;
    const StateBlob *blob = (const StateBlob *)FMUState;
    if (inst == NULL) {
        return fmi3Error;
    }
    if (blob == NULL) {
        return error(inst, "fmi3SetFMUState", "no state given");
    }
    return status_of(inst, sins_instance_restore(&inst->core, blob->bytes, blob->size));
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    (void)instance;
    if (FMUState != NULL && *FMUState != NULL) {
        StateBlob *blob = (StateBlob *)*FMUState;
        free(blob->bytes);
        free(blob);
        *FMUState = NULL;
    }
    return fmi3OK;
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState,
                                      size_t *size)
{
    const StateBlob *blob = (const StateBlob *)FMUState;
    if (instance == NULL || blob == NULL || size == NULL) {
        return fmi3Error;
    }
    *size = blob->size;
    return fmi3OK;
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState,
                                 fmi3Byte serializedState[], size_t size)
{
    const StateBlob *blob = (const StateBlob *)FMUState;
    if (instance == NULL || blob == NULL || serializedState == NULL) {
        return fmi3Error;
    }
    if (size < blob->size) {
        return error((Fmi3Instance *)instance, "fmi3SerializeFMUState", "buffer too small");
    }
    memcpy(serializedState, blob->bytes, blob->size);
    return fmi3OK;
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[],
                                   size_t size, fmi3FMUState *FMUState)
{
    Fmi3Instance *inst = (Fmi3Instance *)instance;
    StateBlob *blob;
    char why[400], text[450];
    if (inst == NULL || FMUState == NULL) {
        return fmi3Error;
    }
    if (sins_state_check((const unsigned char *)serializedState, size, why, sizeof why) != 0) {
        snprintf(text, sizeof text, "rejected state: %s", why);
        return error(inst, "fmi3DeserializeFMUState", text);
    }
    blob = calloc(1, sizeof *blob);
    if (blob == NULL || (blob->bytes = malloc(size)) == NULL) {
        free(blob);
        return error(inst, "fmi3DeserializeFMUState", "out of memory");
    }
    memcpy(blob->bytes, serializedState, size);
    blob->size = size;
    fmi3FreeFMUState(instance, FMUState);
    *FMUState = blob;
    return fmi3OK;
}

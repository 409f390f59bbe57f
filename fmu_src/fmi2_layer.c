/*
 * ClampPipe: the FMI 2.0 layer (Model Exchange and Co-Simulation).
 * It checks the calling sequence and translates to the model; the logic is in instance.c.
 */
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"
#include "model.h"
#include "instance.h"
#include "token.h"

typedef struct {
    Model M;
    fmi2Type type;
    fmi2CallbackFunctions cb;
    char name[128];
    double last_successful_time;
} Instance;

#define INST ((Instance *)c)

static void sink(void *env, int status, const char *category, const char *message)
{
    Instance *I = (Instance *)env;
    if (I->cb.logger) I->cb.logger(I->cb.componentEnvironment, I->name, (fmi2Status)status, category, message);
}

static fmi2Status status2(Status s) { return (fmi2Status)s; }

/* life-cycle guard: returns nonzero if c is usable in one of the allowed phases */
static int allowed(fmi2Component c, const char *fn, unsigned phases)
{
    if (!c) return 0;
    if (!(phases & (1u << INST->M.phase))) {
        model_log(&INST->M, STATUS_ERROR, LOG_ERROR, "%s: not allowed in the current state", fn);
        return 0;
    }
    return 1;
}
#define P(x) (1u << (x))
#define ANY (P(PHASE_INSTANTIATED) | P(PHASE_INITIALIZATION) | P(PHASE_STEP) | P(PHASE_EVENT) | \
             P(PHASE_CONTINUOUS) | P(PHASE_TERMINATED) | P(PHASE_ERROR))
#define RUNNING (P(PHASE_STEP) | P(PHASE_EVENT) | P(PHASE_CONTINUOUS))

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t n, const fmi2String categories[])
{
    if (!allowed(c, "fmi2SetDebugLogging", ANY)) return fmi2Error;
    return status2(instance_set_logging(&INST->M, loggingOn, n, categories));
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn)
{
    Instance *I;
    (void)fmuResourceLocation; (void)visible;
    if (!functions || !instanceName || !*instanceName) return NULL;
    if (!fmuGUID || strcmp(fmuGUID, INSTANTIATION_TOKEN) != 0) {
        if (functions->logger)
            functions->logger(functions->componentEnvironment, instanceName, fmi2Error, "logStatusError",
                              "fmi2Instantiate: the GUID does not match this binary (" INSTANTIATION_TOKEN ")");
        return NULL;
    }
    I = (Instance *)calloc(1, sizeof(Instance));
    if (!I) return NULL;
    I->type = fmuType;
    I->cb = *functions;
    strncpy(I->name, instanceName, sizeof(I->name) - 1);
    model_defaults(&I->M);
    I->M.log_sink = sink;
    I->M.log_env = I;
    I->M.instance_name = I->name;
    I->M.log_mask = loggingOn ? LOG_ALL : (LOG_ERROR | LOG_DISCARD | LOG_WARNING | LOG_FATAL);
    I->M.phase = PHASE_INSTANTIATED;
    return I;
}

void fmi2FreeInstance(fmi2Component c) { free(c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    (void)stopTimeDefined; (void)stopTime;
    if (!allowed(c, "fmi2SetupExperiment", P(PHASE_INSTANTIATED))) return fmi2Error;
    INST->M.start_time = startTime;
    INST->M.time = startTime;
    if (toleranceDefined && tolerance > 0.0) INST->M.rel_tol = tolerance;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    double tol = c ? INST->M.rel_tol : 0.0;
    if (!allowed(c, "fmi2EnterInitializationMode", P(PHASE_INSTANTIATED))) return fmi2Error;
    instance_enter_initialization(&INST->M, INST->M.start_time, 1, tol);
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    if (!allowed(c, "fmi2ExitInitializationMode", P(PHASE_INITIALIZATION))) return fmi2Error;
    INST->M.phase = INST->type == fmi2CoSimulation ? PHASE_STEP : PHASE_EVENT;
    return status2(instance_exit_initialization(&INST->M));
}

fmi2Status fmi2Terminate(fmi2Component c)
{
    if (!allowed(c, "fmi2Terminate", RUNNING | P(PHASE_ERROR))) return fmi2Error;
    INST->M.phase = PHASE_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c)
{
    if (!allowed(c, "fmi2Reset", ANY)) return fmi2Error;
    instance_reset(&INST->M);
    return fmi2OK;
}

/* ---- variables ---- */
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[])
{
    size_t i;
    if (!allowed(c, "fmi2GetReal", ANY)) return fmi2Error;
    for (i = 0; i < nvr; i++)
        if (model_get_real(&INST->M, vr[i], &value[i]) != STATUS_OK) return fmi2Error;
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[])
{
    size_t i;
    if (!allowed(c, "fmi2GetInteger", ANY)) return fmi2Error;
    for (i = 0; i < nvr; i++)
        if (model_get_int(&INST->M, vr[i], &value[i]) != STATUS_OK) return fmi2Error;
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[])
{
    (void)value;
    if (!allowed(c, "fmi2GetBoolean", ANY)) return fmi2Error;
    if (nvr == 0) return fmi2OK;
    model_log(&INST->M, STATUS_ERROR, LOG_ERROR, "fmi2GetBoolean: the model has no Boolean variable %u", vr[0]);
    return fmi2Error;
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[])
{
    (void)value;
    if (!allowed(c, "fmi2GetString", ANY)) return fmi2Error;
    if (nvr == 0) return fmi2OK;
    model_log(&INST->M, STATUS_ERROR, LOG_ERROR, "fmi2GetString: the model has no String variable %u", vr[0]);
    return fmi2Error;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[])
{
    size_t i;
    if (!allowed(c, "fmi2SetReal", P(PHASE_INSTANTIATED) | P(PHASE_INITIALIZATION) | RUNNING)) return fmi2Error;
    for (i = 0; i < nvr; i++)
        if (model_set_real(&INST->M, vr[i], value[i]) != STATUS_OK) return fmi2Error;
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[])
{
    size_t i;
    if (!allowed(c, "fmi2SetInteger", P(PHASE_INSTANTIATED) | P(PHASE_INITIALIZATION) | RUNNING)) return fmi2Error;
    for (i = 0; i < nvr; i++)
        if (model_set_int(&INST->M, vr[i], value[i]) != STATUS_OK) return fmi2Error;
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[])
{
    (void)value;
    if (!allowed(c, "fmi2SetBoolean", ANY)) return fmi2Error;
    if (nvr == 0) return fmi2OK;
    model_log(&INST->M, STATUS_ERROR, LOG_ERROR, "fmi2SetBoolean: the model has no Boolean variable %u", vr[0]);
    return fmi2Error;
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[])
{
    (void)value;
    if (!allowed(c, "fmi2SetString", ANY)) return fmi2Error;
    if (nvr == 0) return fmi2OK;
    model_log(&INST->M, STATUS_ERROR, LOG_ERROR, "fmi2SetString: the model has no String variable %u", vr[0]);
    return fmi2Error;
}

/* ---- FMU state ---- */
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *state)
{
    if (!allowed(c, "fmi2GetFMUstate", ANY & ~P(PHASE_ERROR))) return fmi2Error;
    return status2(instance_get_state(&INST->M, state));
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state)
{
    if (!allowed(c, "fmi2SetFMUstate", ANY & ~P(PHASE_ERROR))) return fmi2Error;
    return status2(instance_set_state(&INST->M, state));
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *state)
{
    if (!c) return fmi2Error;
    instance_free_state(state);
    return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate state, size_t *size)
{
    (void)state;
    if (!c) return fmi2Error;
    *size = instance_state_size();
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate state, fmi2Byte bytes[], size_t size)
{
    if (!c) return fmi2Error;
    return status2(instance_serialize(&INST->M, state, (unsigned char *)bytes, size));
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte bytes[], size_t size, fmi2FMUstate *state)
{
    if (!c) return fmi2Error;
    return status2(instance_deserialize(&INST->M, (const unsigned char *)bytes, size, state));
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[], size_t nUnknown,
                                        const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                        const fmi2Real dvKnown[], fmi2Real dvUnknown[])
{
    if (!allowed(c, "fmi2GetDirectionalDerivative", P(PHASE_INITIALIZATION) | RUNNING)) return fmi2Error;
    return status2(instance_directional(&INST->M, vUnknown_ref, nUnknown, vKnown_ref, nKnown, dvKnown, dvUnknown));
}

/* ---- Model Exchange ---- */
fmi2Status fmi2EnterEventMode(fmi2Component c)
{
    if (!allowed(c, "fmi2EnterEventMode", P(PHASE_CONTINUOUS) | P(PHASE_EVENT))) return fmi2Error;
    INST->M.phase = PHASE_EVENT;
    return fmi2OK;
}

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info)
{
    int changed, defined;
    double next;
    if (!allowed(c, "fmi2NewDiscreteStates", P(PHASE_EVENT))) return fmi2Error;
    instance_update_discrete(&INST->M, &changed, &defined, &next);
    info->newDiscreteStatesNeeded = fmi2False;
    info->terminateSimulation = INST->M.escaped ? fmi2True : fmi2False;
    info->nominalsOfContinuousStatesChanged = fmi2False;
    info->valuesOfContinuousStatesChanged = changed ? fmi2True : fmi2False;
    info->nextEventTimeDefined = defined ? fmi2True : fmi2False;
    info->nextEventTime = next;
    return fmi2OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c)
{
    if (!allowed(c, "fmi2EnterContinuousTimeMode", P(PHASE_EVENT))) return fmi2Error;
    INST->M.phase = PHASE_CONTINUOUS;
    return fmi2OK;
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode, fmi2Boolean *terminateSimulation)
{
    int terminate;
    Status s;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!allowed(c, "fmi2CompletedIntegratorStep", P(PHASE_CONTINUOUS))) return fmi2Error;
    s = instance_completed_step(&INST->M, &terminate);
    *enterEventMode = fmi2False;
    *terminateSimulation = terminate ? fmi2True : fmi2False;
    return status2(s);
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time)
{
    if (!allowed(c, "fmi2SetTime", P(PHASE_EVENT) | P(PHASE_CONTINUOUS))) return fmi2Error;
    return status2(instance_set_time(&INST->M, time));
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx)
{
    if (!allowed(c, "fmi2SetContinuousStates", P(PHASE_CONTINUOUS) | P(PHASE_EVENT))) return fmi2Error;
    return status2(instance_set_states(&INST->M, x, nx));
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx)
{
    if (!allowed(c, "fmi2GetDerivatives", P(PHASE_INITIALIZATION) | RUNNING | P(PHASE_TERMINATED))) return fmi2Error;
    if (nx != N_STATES) {
        model_log(&INST->M, STATUS_ERROR, LOG_ERROR, "fmi2GetDerivatives: nx = %lu, the model has %d states",
                  (unsigned long)nx, N_STATES);
        return fmi2Error;
    }
    model_derivatives(&INST->M, INST->M.time, INST->M.s, INST->M.mode, derivatives);
    return fmi2OK;
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[], size_t ni)
{
    if (!allowed(c, "fmi2GetEventIndicators", P(PHASE_INITIALIZATION) | RUNNING | P(PHASE_TERMINATED))) return fmi2Error;
    if (ni != N_EVENT_INDICATORS) {
        model_log(&INST->M, STATUS_ERROR, LOG_ERROR, "fmi2GetEventIndicators: ni = %lu, the model has %d",
                  (unsigned long)ni, N_EVENT_INDICATORS);
        return fmi2Error;
    }
    model_event_indicators(&INST->M, INST->M.s, eventIndicators);
    return fmi2OK;
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx)
{
    size_t i;
    if (!allowed(c, "fmi2GetContinuousStates", P(PHASE_INITIALIZATION) | RUNNING | P(PHASE_TERMINATED))) return fmi2Error;
    if (nx != N_STATES) return fmi2Error;
    for (i = 0; i < nx; i++) x[i] = INST->M.s[i];
    return fmi2OK;
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx)
{
    size_t i;
    if (!allowed(c, "fmi2GetNominalsOfContinuousStates", ANY)) return fmi2Error;
    if (nx != N_STATES) return fmi2Error;
    for (i = 0; i < nx; i++) x_nominal[i] = 1.0;
    return fmi2OK;
}

/* ---- Co-Simulation ---- */
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[])
{
    (void)vr; (void)order; (void)value; (void)nvr;
    if (!c) return fmi2Error;
    model_log(&INST->M, STATUS_ERROR, LOG_ERROR, "fmi2SetRealInputDerivatives: inputs are held constant "
              "over a step (canInterpolateInputs = false)");
    return fmi2Error;
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[])
{
    (void)vr; (void)order; (void)value; (void)nvr;
    if (!c) return fmi2Error;
    model_log(&INST->M, STATUS_ERROR, LOG_ERROR, "fmi2GetRealOutputDerivatives: not provided "
              "(maxOutputDerivativeOrder = 0)");
    return fmi2Error;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    Status s;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!c) return fmi2Error;
    if (INST->type != fmi2CoSimulation) {
        model_log(&INST->M, STATUS_ERROR, LOG_ERROR, "fmi2DoStep: the instance is Model Exchange");
        return fmi2Error;
    }
    s = instance_do_step(&INST->M, currentCommunicationPoint, communicationStepSize, &INST->last_successful_time);
    return status2(s);
}

fmi2Status fmi2CancelStep(fmi2Component c)
{
    if (!c) return fmi2Error;
    model_log(&INST->M, STATUS_ERROR, LOG_ERROR, "fmi2CancelStep: doStep is synchronous; nothing to cancel");
    return fmi2Error;
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value)
{
    if (!c) return fmi2Error;
    if (s == fmi2DoStepStatus) { *value = INST->M.escaped ? fmi2Discard : fmi2OK; return fmi2OK; }
    return fmi2Discard;
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value)
{
    if (!c) return fmi2Error;
    if (s == fmi2LastSuccessfulTime) { *value = INST->last_successful_time; return fmi2OK; }
    return fmi2Discard;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value)
{
    (void)s; (void)value;
    return c ? fmi2Discard : fmi2Error;
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value)
{
    if (!c) return fmi2Error;
    if (s == fmi2Terminated) { *value = INST->M.escaped ? fmi2True : fmi2False; return fmi2OK; }
    return fmi2Discard;
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value)
{
    (void)s; (void)value;
    return c ? fmi2Discard : fmi2Error;
}

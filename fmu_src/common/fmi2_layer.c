/*
 * The FMI 2.0 layer (Model Exchange and Co-Simulation), one for every model: compiled once per
 * model, on the model's config.h, model.h and instance.h (model_interface.h).
 * It checks the calling sequence and translates types and status codes; the logic is in
 * fmu_life_cycle.c, fmu_state.c and fmu_instance.c, and in the model's instance.c.
 * Memory: FMI2_USES_MEMORY_CALLBACKS (config.h).
 */
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"
#include "instance.h"
#include "fmu_instance.h"
#include "token.h"

typedef struct {
    Model M;
    fmi2Type type;
    fmi2CallbackFunctions cb;
    char name[128];
    double last_successful_time;
    int restored;               /* Model Exchange: a state was set and no event mode followed yet */
    int tolerance_defined;      /* fmi2SetupExperiment's tolerance, for fmi2EnterInitializationMode */
    double tolerance;
} Instance;

#define INST ((Instance *)c)

static void sink(void *env, int status, const char *category, const char *message)
{
    Instance *I = (Instance *)env;
    if (I->cb.logger) I->cb.logger(I->cb.componentEnvironment, I->name, (fmi2Status)status, category, message);
}

/* the importer's memory functions if the model uses them and the importer gives both, else the
   C library's */
static int importer_memory(const fmi2CallbackFunctions *cb)
{
    return FMI2_USES_MEMORY_CALLBACKS && cb->allocateMemory && cb->freeMemory;
}

static void *mem_alloc(void *env, size_t n, size_t size)
{
    const fmi2CallbackFunctions *cb = (const fmi2CallbackFunctions *)env;
    return importer_memory(cb) ? cb->allocateMemory(n, size) : calloc(n, size);
}

static void mem_free(void *env, void *p)
{
    const fmi2CallbackFunctions *cb = (const fmi2CallbackFunctions *)env;
    if (importer_memory(cb)) cb->freeMemory(p); else free(p);
}

static fmi2Status status2(Status s) { return (fmi2Status)s; }

/* life-cycle guard: nonzero if c is usable in one of the allowed phases */
static int allowed(fmi2Component c, const char *fn, unsigned phases)
{
    return c && fmu_allowed(&INST->M, fn, phases);
}

static fmi2Status no_variables(fmi2Component c, const char *fn, size_t nvr, const fmi2ValueReference vr[])
{
    return c ? status2(fmu_no_variables(&INST->M, fn, nvr, vr)) : fmi2Error;
}

static fmi2Status unsupported(fmi2Component c, const char *fn)
{
    return c ? status2(fmu_unsupported(&INST->M, fn)) : fmi2Error;
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t n, const fmi2String categories[])
{
    if (!allowed(c, "fmi2SetDebugLogging", ANY_PHASE)) return fmi2Error;
    return status2(fmu_set_logging(&INST->M, loggingOn, n, categories));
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
    if (fmuType != fmi2ModelExchange && fmuType != fmi2CoSimulation) {
        if (functions->logger)
            functions->logger(functions->componentEnvironment, instanceName, fmi2Error, "logStatusError",
                              "fmi2Instantiate: unknown fmuType");
        return NULL;
    }
    I = (Instance *)mem_alloc((void *)functions, 1, sizeof(Instance));
    if (!I) return NULL;
    memset(I, 0, sizeof(*I));
    I->type = fmuType;
    I->cb = *functions;
    strncpy(I->name, instanceName, sizeof(I->name) - 1);
    instance_init(&I->M, mem_alloc, mem_free, &I->cb);
    fmu_attach(&I->M, I->name, sink, I, loggingOn);
    return I;
}

void fmi2FreeInstance(fmi2Component c)
{
    fmi2CallbackFunctions cb;
    if (!c) return;
    instance_release(&INST->M);
    cb = INST->cb;
    mem_free(&cb, c);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    (void)stopTimeDefined; (void)stopTime;
    if (!allowed(c, "fmi2SetupExperiment", IN_PHASE(PHASE_INSTANTIATED))) return fmi2Error;
    if (fmu_check_start_time(&INST->M, "fmi2SetupExperiment", startTime) != STATUS_OK) return fmi2Error;
    INST->M.core.start_time = startTime;
    INST->M.core.time = startTime;
    INST->tolerance_defined = toleranceDefined;
    INST->tolerance = tolerance;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    if (!allowed(c, "fmi2EnterInitializationMode", IN_PHASE(PHASE_INSTANTIATED))) return fmi2Error;
    instance_enter_initialization(&INST->M, INST->M.core.start_time, INST->tolerance_defined, INST->tolerance);
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    if (!allowed(c, "fmi2ExitInitializationMode", IN_PHASE(PHASE_INITIALIZATION))) return fmi2Error;
    INST->last_successful_time = INST->M.core.time;
    return status2(instance_exit_initialization(&INST->M, INST->type == fmi2CoSimulation ? PHASE_STEP : PHASE_EVENT));
}

fmi2Status fmi2Terminate(fmi2Component c)
{
    if (!allowed(c, "fmi2Terminate", RUNNING_PHASES | IN_PHASE(PHASE_ERROR))) return fmi2Error;
    INST->M.core.phase = PHASE_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c)
{
    if (!allowed(c, "fmi2Reset", ANY_PHASE)) return fmi2Error;
    instance_reset(&INST->M);
    INST->last_successful_time = 0.0;
    INST->tolerance_defined = 0;
    return fmi2OK;
}

/* ---- variables ---- */
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[])
{
    size_t i;
    if (!allowed(c, "fmi2GetReal", ANY_PHASE)) return fmi2Error;
    for (i = 0; i < nvr; i++)
        if (model_get_real(&INST->M, vr[i], &value[i]) != STATUS_OK) return fmi2Error;
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[])
{
    size_t i;
    if (!allowed(c, "fmi2GetInteger", ANY_PHASE)) return fmi2Error;
    for (i = 0; i < nvr; i++)
        if (model_get_int(&INST->M, vr[i], &value[i]) != STATUS_OK) return fmi2Error;
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[])
{
#if defined(HAS_BOOLEANS) && HAS_BOOLEANS
    size_t i;
    int v;
    if (!allowed(c, "fmi2GetBoolean", ANY_PHASE)) return fmi2Error;
    for (i = 0; i < nvr; i++) {
        if (model_get_bool(&INST->M, vr[i], &v) != STATUS_OK) return fmi2Error;
        value[i] = v ? fmi2True : fmi2False;
    }
    return fmi2OK;
#else
    (void)value;
    return no_variables(c, "fmi2GetBoolean", nvr, vr);
#endif
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[])
{
    (void)value;
    return no_variables(c, "fmi2GetString", nvr, vr);
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[])
{
    size_t i;
    if (!allowed(c, "fmi2SetReal", SETTABLE_PHASES)) return fmi2Error;
    for (i = 0; i < nvr; i++)
        if (model_set_real(&INST->M, vr[i], value[i]) != STATUS_OK) return fmi2Error;
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[])
{
    size_t i;
    if (!allowed(c, "fmi2SetInteger", SETTABLE_PHASES)) return fmi2Error;
    for (i = 0; i < nvr; i++)
        if (model_set_int(&INST->M, vr[i], value[i]) != STATUS_OK) return fmi2Error;
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[])
{
#if defined(HAS_BOOLEANS) && HAS_BOOLEANS
    size_t i;
    if (!allowed(c, "fmi2SetBoolean", SETTABLE_PHASES)) return fmi2Error;
    for (i = 0; i < nvr; i++)
        if (model_set_bool(&INST->M, vr[i], value[i] != fmi2False) != STATUS_OK) return fmi2Error;
    return fmi2OK;
#else
    (void)value;
    return no_variables(c, "fmi2SetBoolean", nvr, vr);
#endif
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[])
{
    (void)value;
    return no_variables(c, "fmi2SetString", nvr, vr);
}

/* ---- FMU state ---- */
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *state)
{
    if (!allowed(c, "fmi2GetFMUstate", ANY_PHASE & ~IN_PHASE(PHASE_ERROR))) return fmi2Error;
    return status2(instance_get_state(&INST->M, state));
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state)
{
    Status s;
    if (!allowed(c, "fmi2SetFMUstate", ANY_PHASE & ~IN_PHASE(PHASE_ERROR))) return fmi2Error;
    s = instance_set_state(&INST->M, state);
    if (s == STATUS_OK) {
        fmu_adopt_phase(&INST->M, INST->type == fmi2CoSimulation);
        INST->last_successful_time = INST->M.core.time;
        INST->restored = INST->type == fmi2ModelExchange;
    }
    return status2(s);
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *state)
{
    if (!c) return fmi2Error;
    return status2(instance_free_state(&INST->M, state));
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate state, size_t *size)
{
    (void)state;
    if (!c) return fmi2Error;
    *size = state_size();
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate state, fmi2Byte bytes[], size_t size)
{
    if (!c) return fmi2Error;
    return status2(fmu_serialize(&INST->M, state, (unsigned char *)bytes, size));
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
#if PROVIDES_DIRECTIONAL_DERIVATIVE
    if (!allowed(c, "fmi2GetDirectionalDerivative", IN_PHASE(PHASE_INITIALIZATION) | RUNNING_PHASES)) return fmi2Error;
    return status2(instance_directional(&INST->M, vUnknown_ref, nUnknown, vKnown_ref, nKnown, dvKnown, dvUnknown));
#else
    (void)vUnknown_ref; (void)nUnknown; (void)vKnown_ref; (void)nKnown; (void)dvKnown; (void)dvUnknown;
    return unsupported(c, "fmi2GetDirectionalDerivative (providesDirectionalDerivative = false)");
#endif
}

/* ---- Model Exchange ---- */
fmi2Status fmi2EnterEventMode(fmi2Component c)
{
    if (!allowed(c, "fmi2EnterEventMode", IN_PHASE(PHASE_CONTINUOUS) | IN_PHASE(PHASE_EVENT))) return fmi2Error;
    INST->M.core.phase = PHASE_EVENT;
    INST->restored = 0;         /* the event iteration announces the next time event */
    return fmi2OK;
}

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info)
{
    int changed, defined;
    double next;
    Status s;
    if (!allowed(c, "fmi2NewDiscreteStates", IN_PHASE(PHASE_EVENT))) return fmi2Error;
    s = instance_update_discrete(&INST->M, &changed, &defined, &next);
    INST->restored = 0;         /* the next time event is announced here */
    info->newDiscreteStatesNeeded = fmi2False;
    info->terminateSimulation = instance_terminated(&INST->M) ? fmi2True : fmi2False;
    info->nominalsOfContinuousStatesChanged = fmi2False;
    info->valuesOfContinuousStatesChanged = changed ? fmi2True : fmi2False;
    info->nextEventTimeDefined = defined ? fmi2True : fmi2False;
    info->nextEventTime = next;
    return status2(s);
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c)
{
    if (!allowed(c, "fmi2EnterContinuousTimeMode", IN_PHASE(PHASE_EVENT))) return fmi2Error;
    INST->M.core.phase = PHASE_CONTINUOUS;
    return fmi2OK;
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode, fmi2Boolean *terminateSimulation)
{
    int terminate, enter;
    Status s;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!allowed(c, "fmi2CompletedIntegratorStep", IN_PHASE(PHASE_CONTINUOUS))) return fmi2Error;
    s = instance_completed_step(&INST->M, &enter, &terminate);
    /* after a restored state the importer may not know the next time event (it learns it only in
       event mode): the first completed step asks for event mode, where it is announced */
    *enterEventMode = enter || INST->restored ? fmi2True : fmi2False;
    INST->restored = 0;
    *terminateSimulation = terminate ? fmi2True : fmi2False;
    return status2(s);
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time)
{
    if (!allowed(c, "fmi2SetTime", IN_PHASE(PHASE_EVENT) | IN_PHASE(PHASE_CONTINUOUS))) return fmi2Error;
    return status2(fmu_set_time(&INST->M, time));
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx)
{
    if (!allowed(c, "fmi2SetContinuousStates", IN_PHASE(PHASE_CONTINUOUS) | IN_PHASE(PHASE_EVENT))) return fmi2Error;
    if (fmu_check_states(&INST->M, "fmi2SetContinuousStates", nx) != STATUS_OK) return fmi2Error;
    return status2(instance_set_states(&INST->M, x, nx));
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx)
{
    if (!allowed(c, "fmi2GetDerivatives", EVALUABLE_PHASES)) return fmi2Error;
    if (fmu_check_states(&INST->M, "fmi2GetDerivatives", nx) != STATUS_OK) return fmi2Error;
    return status2(instance_get_derivatives(&INST->M, derivatives, nx));
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[], size_t ni)
{
    if (!allowed(c, "fmi2GetEventIndicators", EVALUABLE_PHASES)) return fmi2Error;
    if (fmu_check_indicators(&INST->M, "fmi2GetEventIndicators", ni) != STATUS_OK) return fmi2Error;
    return status2(instance_get_event_indicators(&INST->M, eventIndicators, ni));
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx)
{
    if (!allowed(c, "fmi2GetContinuousStates", EVALUABLE_PHASES)) return fmi2Error;
    if (fmu_check_states(&INST->M, "fmi2GetContinuousStates", nx) != STATUS_OK) return fmi2Error;
    return status2(instance_get_states(&INST->M, x, nx));
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx)
{
    if (!allowed(c, "fmi2GetNominalsOfContinuousStates", ANY_PHASE)) return fmi2Error;
    if (fmu_check_states(&INST->M, "fmi2GetNominalsOfContinuousStates", nx) != STATUS_OK) return fmi2Error;
    fmu_nominals(x_nominal, nx);
    return fmi2OK;
}

/* ---- Co-Simulation ---- */
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[])
{
    (void)vr; (void)order; (void)value;
    if (!c) return fmi2Error;
    if (nvr == 0) return fmi2OK;
    return unsupported(c, "fmi2SetRealInputDerivatives (canInterpolateInputs = false)");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[])
{
    (void)vr; (void)order; (void)value; (void)nvr;
    return unsupported(c, "fmi2GetRealOutputDerivatives (maxOutputDerivativeOrder = 0)");
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!c) return fmi2Error;
    if (INST->type != fmi2CoSimulation) {
        model_log(&INST->M, STATUS_ERROR, LOG_ERROR, "fmi2DoStep: the instance is Model Exchange");
        return fmi2Error;
    }
    return status2(instance_do_step(&INST->M, currentCommunicationPoint, communicationStepSize,
                                    &INST->last_successful_time));
}

fmi2Status fmi2CancelStep(fmi2Component c)
{
    return unsupported(c, "fmi2CancelStep (doStep is synchronous; nothing to cancel)");
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value)
{
    if (!c) return fmi2Error;
    if (s == fmi2DoStepStatus) { *value = instance_terminated(&INST->M) ? fmi2Discard : fmi2OK; return fmi2OK; }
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
    if (s == fmi2Terminated) { *value = instance_terminated(&INST->M) ? fmi2True : fmi2False; return fmi2OK; }
    return fmi2Discard;
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value)
{
    (void)s; (void)value;
    return c ? fmi2Discard : fmi2Error;
}

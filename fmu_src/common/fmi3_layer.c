/*
 * The FMI 3.0 layer (Model Exchange and Co-Simulation), one for every model: compiled once per
 * model, on the model's config.h, model.h and instance.h (model_interface.h).
 * It checks the calling sequence and translates types and status codes; the logic is in
 * fmu_life_cycle.c, fmu_state.c and fmu_instance.c, and in the model's instance.c. Variables: Float64, and the model's integers as
 * Int64 or Int32 (FMI3_INTEGER_BITS in config.h).
 * The functions are exported without a prefix (FMI3_FUNCTION_PREFIX is not defined), as a
 * binary FMU needs; a source build may define FMI3_FUNCTION_PREFIX or
 * FMI3_OVERRIDE_FUNCTION_PREFIX as the headers allow.
 */
#include <stdlib.h>
#include <string.h>
#include "fmi3Functions.h"
#include "instance.h"
#include "fmu_instance.h"
#include "token.h"

typedef enum { TYPE_ME, TYPE_CS } InterfaceType;

typedef struct {
    Model M;
    InterfaceType type;
    fmi3InstanceEnvironment env;
    fmi3LogMessageCallback log;
    char name[128];
    int restored;               /* Model Exchange: a state was set and no event mode followed yet */
} Instance;

#define INST ((Instance *)instance)

static void sink(void *env, int status, const char *category, const char *message)
{
    Instance *I = (Instance *)env;
    if (I->log) I->log(I->env, (fmi3Status)status, category, message);
}

static void *mem_alloc(void *env, size_t n, size_t size) { (void)env; return calloc(n, size); }
static void mem_free(void *env, void *p) { (void)env; free(p); }

static fmi3Status status3(Status s) { return (fmi3Status)s; }

static int allowed(fmi3Instance instance, const char *fn, unsigned phases)
{
    return instance && fmu_allowed(&INST->M, fn, phases);
}

static fmi3Status no_variables(fmi3Instance instance, const char *fn, size_t n, const fmi3ValueReference vr[])
{
    return instance ? status3(fmu_no_variables(&INST->M, fn, n, vr)) : fmi3Error;
}

static fmi3Status unsupported(fmi3Instance instance, const char *fn)
{
    return instance ? status3(fmu_unsupported(&INST->M, fn)) : fmi3Error;
}

const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[])
{
    if (!allowed(instance, "fmi3SetDebugLogging", ANY_PHASE)) return fmi3Error;
    return status3(fmu_set_logging(&INST->M, loggingOn, nCategories, categories));
}

static fmi3Instance instantiate(fmi3String instanceName, fmi3String token, fmi3Boolean loggingOn,
                                fmi3InstanceEnvironment env, fmi3LogMessageCallback log, InterfaceType type)
{
    Instance *I;
    if (!instanceName || !*instanceName) return NULL;
    if (!token || strcmp(token, INSTANTIATION_TOKEN) != 0) {
        if (log) log(env, fmi3Error, "logStatusError",
                     "fmi3Instantiate: the instantiation token does not match this binary (" INSTANTIATION_TOKEN ")");
        return NULL;
    }
    I = (Instance *)calloc(1, sizeof(Instance));
    if (!I) return NULL;
    I->type = type;
    I->env = env;
    I->log = log;
    strncpy(I->name, instanceName, sizeof(I->name) - 1);
    instance_init(&I->M, mem_alloc, mem_free, NULL);
    fmu_attach(&I->M, I->name, sink, I, loggingOn);
    return I;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage)
{
    (void)resourcePath; (void)visible;
    return instantiate(instanceName, instantiationToken, loggingOn, instanceEnvironment, logMessage, TYPE_ME);
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,
                                         fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                         fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
                                         const fmi3ValueReference requiredIntermediateVariables[],
                                         size_t nRequiredIntermediateVariables,
                                         fmi3InstanceEnvironment instanceEnvironment,
                                         fmi3LogMessageCallback logMessage,
                                         fmi3IntermediateUpdateCallback intermediateUpdate)
{
    (void)resourcePath; (void)visible; (void)earlyReturnAllowed; (void)requiredIntermediateVariables;
    (void)nRequiredIntermediateVariables; (void)intermediateUpdate;
    if (eventModeUsed) {
        if (logMessage) logMessage(instanceEnvironment, fmi3Error, "logStatusError",
                                   "fmi3InstantiateCoSimulation: event mode is not supported (hasEventMode = false)");
        return NULL;
    }
    return instantiate(instanceName, instantiationToken, loggingOn, instanceEnvironment, logMessage, TYPE_CS);
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken,
                                               fmi3String resourcePath, fmi3Boolean visible,
                                               fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment,
                                               fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate,
                                               fmi3LockPreemptionCallback lockPreemption,
                                               fmi3UnlockPreemptionCallback unlockPreemption)
{
    (void)instanceName; (void)instantiationToken; (void)resourcePath; (void)visible; (void)loggingOn;
    (void)clockUpdate; (void)lockPreemption; (void)unlockPreemption;
    if (logMessage) logMessage(instanceEnvironment, fmi3Error, "logStatusError",
                               "fmi3InstantiateScheduledExecution: Scheduled Execution is not supported");
    return NULL;
}

void fmi3FreeInstance(fmi3Instance instance)
{
    if (!instance) return;
    instance_release(&INST->M);
    free(instance);
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime)
{
    (void)stopTimeDefined; (void)stopTime;
    if (!allowed(instance, "fmi3EnterInitializationMode", IN_PHASE(PHASE_INSTANTIATED))) return fmi3Error;
    if (fmu_check_start_time(&INST->M, "fmi3EnterInitializationMode", startTime) != STATUS_OK) return fmi3Error;
    instance_enter_initialization(&INST->M, startTime, toleranceDefined, tolerance);
    return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance)
{
    if (!allowed(instance, "fmi3ExitInitializationMode", IN_PHASE(PHASE_INITIALIZATION))) return fmi3Error;
    return status3(instance_exit_initialization(&INST->M, INST->type == TYPE_CS ? PHASE_STEP : PHASE_EVENT));
}

fmi3Status fmi3EnterEventMode(fmi3Instance instance)
{
    if (!allowed(instance, "fmi3EnterEventMode", IN_PHASE(PHASE_CONTINUOUS) | IN_PHASE(PHASE_EVENT))) return fmi3Error;
    INST->M.core.phase = PHASE_EVENT;
    INST->restored = 0;         /* the event iteration announces the next time event */
    return fmi3OK;
}

fmi3Status fmi3Terminate(fmi3Instance instance)
{
    if (!allowed(instance, "fmi3Terminate", RUNNING_PHASES | IN_PHASE(PHASE_ERROR))) return fmi3Error;
    INST->M.core.phase = PHASE_TERMINATED;
    return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance instance)
{
    if (!allowed(instance, "fmi3Reset", ANY_PHASE)) return fmi3Error;
    instance_reset(&INST->M);
    return fmi3OK;
}

/* ---- variables ---- */
static fmi3Status no_arrays(fmi3Instance instance, const char *fn)
{
    model_log(&INST->M, STATUS_ERROR, LOG_ERROR, "%s (arrays): not supported by this FMU", fn);
    return fmi3Error;
}

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                          fmi3Float64 values[], size_t nValues)
{
    size_t i;
    if (!allowed(instance, "fmi3GetFloat64", ANY_PHASE)) return fmi3Error;
    if (nValues < nvr) return no_arrays(instance, "fmi3GetFloat64");
    for (i = 0; i < nvr; i++)
        if (model_get_real(&INST->M, vr[i], &values[i]) != STATUS_OK) return fmi3Error;
    return fmi3OK;
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                          const fmi3Float64 values[], size_t nValues)
{
    size_t i;
    if (!allowed(instance, "fmi3SetFloat64", SETTABLE_PHASES)) return fmi3Error;
    if (nValues < nvr) return no_arrays(instance, "fmi3SetFloat64");
    for (i = 0; i < nvr; i++)
        if (model_set_real(&INST->M, vr[i], values[i]) != STATUS_OK) return fmi3Error;
    return fmi3OK;
}

/* The model's integers are int; FMI 3 carries them as Int64 or Int32 (one of v64, v32 is given). */
static fmi3Status get_integers(fmi3Instance instance, const char *fn, const fmi3ValueReference vr[], size_t nvr,
                               fmi3Int64 v64[], fmi3Int32 v32[], size_t nValues)
{
    size_t i;
    int v;
    if (!allowed(instance, fn, ANY_PHASE)) return fmi3Error;
    if (nValues < nvr) return no_arrays(instance, fn);
    for (i = 0; i < nvr; i++) {
        if (model_get_int(&INST->M, vr[i], &v) != STATUS_OK) return fmi3Error;
        if (v64) v64[i] = v; else v32[i] = (fmi3Int32)v;
    }
    return fmi3OK;
}

static fmi3Status set_integers(fmi3Instance instance, const char *fn, const fmi3ValueReference vr[], size_t nvr,
                               const fmi3Int64 v64[], const fmi3Int32 v32[], size_t nValues)
{
    size_t i;
    if (!allowed(instance, fn, SETTABLE_PHASES)) return fmi3Error;
    if (nValues < nvr) return no_arrays(instance, fn);
    for (i = 0; i < nvr; i++) {
        if (v64 && (v64[i] < -2147483647LL || v64[i] > 2147483647LL)) {
            model_log(&INST->M, STATUS_ERROR, LOG_ERROR, "%s: value out of range for vr %u", fn, vr[i]);
            return fmi3Error;
        }
        if (model_set_int(&INST->M, vr[i], v64 ? (int)v64[i] : (int)v32[i]) != STATUS_OK) return fmi3Error;
    }
    return fmi3OK;
}

#define NO_GET(NAME, T) \
    fmi3Status NAME(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, T values[], size_t nValues) \
    { (void)values; (void)nValues; return no_variables(instance, #NAME, nvr, vr); }
#define NO_SET(NAME, T) \
    fmi3Status NAME(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const T values[], size_t nValues) \
    { (void)values; (void)nValues; return no_variables(instance, #NAME, nvr, vr); }

#if FMI3_INTEGER_BITS == 64
fmi3Status fmi3GetInt64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                        fmi3Int64 values[], size_t nValues)
{ return get_integers(instance, "fmi3GetInt64", vr, nvr, values, NULL, nValues); }
fmi3Status fmi3SetInt64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                        const fmi3Int64 values[], size_t nValues)
{ return set_integers(instance, "fmi3SetInt64", vr, nvr, values, NULL, nValues); }
NO_GET(fmi3GetInt32, fmi3Int32)
NO_SET(fmi3SetInt32, fmi3Int32)
#elif FMI3_INTEGER_BITS == 32
fmi3Status fmi3GetInt32(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                        fmi3Int32 values[], size_t nValues)
{ return get_integers(instance, "fmi3GetInt32", vr, nvr, NULL, values, nValues); }
fmi3Status fmi3SetInt32(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                        const fmi3Int32 values[], size_t nValues)
{ return set_integers(instance, "fmi3SetInt32", vr, nvr, NULL, values, nValues); }
NO_GET(fmi3GetInt64, fmi3Int64)
NO_SET(fmi3SetInt64, fmi3Int64)
#else
#error "FMI3_INTEGER_BITS (config.h) must be 64 or 32"
#endif

NO_GET(fmi3GetFloat32, fmi3Float32)
NO_GET(fmi3GetInt8, fmi3Int8)
NO_GET(fmi3GetUInt8, fmi3UInt8)
NO_GET(fmi3GetInt16, fmi3Int16)
NO_GET(fmi3GetUInt16, fmi3UInt16)
NO_GET(fmi3GetUInt32, fmi3UInt32)
NO_GET(fmi3GetUInt64, fmi3UInt64)
#if defined(HAS_BOOLEANS) && HAS_BOOLEANS
fmi3Status fmi3GetBoolean(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                          fmi3Boolean values[], size_t nValues)
{
    size_t i;
    int v;
    if (!allowed(instance, "fmi3GetBoolean", ANY_PHASE)) return fmi3Error;
    if (nValues < nvr) return no_arrays(instance, "fmi3GetBoolean");
    for (i = 0; i < nvr; i++) {
        if (model_get_bool(&INST->M, vr[i], &v) != STATUS_OK) return fmi3Error;
        values[i] = v ? fmi3True : fmi3False;
    }
    return fmi3OK;
}

fmi3Status fmi3SetBoolean(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                          const fmi3Boolean values[], size_t nValues)
{
    size_t i;
    if (!allowed(instance, "fmi3SetBoolean", SETTABLE_PHASES)) return fmi3Error;
    if (nValues < nvr) return no_arrays(instance, "fmi3SetBoolean");
    for (i = 0; i < nvr; i++)
        if (model_set_bool(&INST->M, vr[i], values[i] != fmi3False) != STATUS_OK) return fmi3Error;
    return fmi3OK;
}
#else
NO_GET(fmi3GetBoolean, fmi3Boolean)
NO_SET(fmi3SetBoolean, fmi3Boolean)
#endif
NO_GET(fmi3GetString, fmi3String)
NO_SET(fmi3SetFloat32, fmi3Float32)
NO_SET(fmi3SetInt8, fmi3Int8)
NO_SET(fmi3SetUInt8, fmi3UInt8)
NO_SET(fmi3SetInt16, fmi3Int16)
NO_SET(fmi3SetUInt16, fmi3UInt16)
NO_SET(fmi3SetUInt32, fmi3UInt32)
NO_SET(fmi3SetUInt64, fmi3UInt64)
NO_SET(fmi3SetString, fmi3String)

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                         size_t valueSizes[], fmi3Binary values[], size_t nValues)
{
    (void)valueSizes; (void)values; (void)nValues;
    return no_variables(instance, "fmi3GetBinary", nvr, vr);
}

fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                         const size_t valueSizes[], const fmi3Binary values[], size_t nValues)
{
    (void)valueSizes; (void)values; (void)nValues;
    return no_variables(instance, "fmi3SetBinary", nvr, vr);
}

fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Clock values[])
{
    (void)values;
    return no_variables(instance, "fmi3GetClock", nvr, vr);
}

fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const fmi3Clock values[])
{
    (void)values;
    return no_variables(instance, "fmi3SetClock", nvr, vr);
}

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance, fmi3ValueReference valueReference,
                                               size_t *nDependencies)
{
    (void)valueReference; (void)nDependencies;
    return unsupported(instance, "fmi3GetNumberOfVariableDependencies");
}

fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference dependent,
                                       size_t elementIndicesOfDependent[], fmi3ValueReference independents[],
                                       size_t elementIndicesOfIndependents[], fmi3DependencyKind dependencyKinds[],
                                       size_t nDependencies)
{
    (void)dependent; (void)elementIndicesOfDependent; (void)independents; (void)elementIndicesOfIndependents;
    (void)dependencyKinds; (void)nDependencies;
    return unsupported(instance, "fmi3GetVariableDependencies");
}

/* ---- FMU state ---- */
fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *state)
{
    if (!allowed(instance, "fmi3GetFMUState", ANY_PHASE & ~IN_PHASE(PHASE_ERROR))) return fmi3Error;
    return status3(instance_get_state(&INST->M, state));
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState state)
{
    Status s;
    if (!allowed(instance, "fmi3SetFMUState", ANY_PHASE & ~IN_PHASE(PHASE_ERROR))) return fmi3Error;
    s = instance_set_state(&INST->M, state);
    if (s == STATUS_OK) {
        fmu_adopt_phase(&INST->M, INST->type == TYPE_CS);
        INST->restored = INST->type == TYPE_ME;
    }
    return status3(s);
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *state)
{
    if (!instance) return fmi3Error;
    return status3(instance_free_state(&INST->M, state));
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState state, size_t *size)
{
    (void)state;
    if (!instance) return fmi3Error;
    *size = state_size();
    return fmi3OK;
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState state, fmi3Byte bytes[], size_t size)
{
    if (!instance) return fmi3Error;
    return status3(fmu_serialize(&INST->M, state, (unsigned char *)bytes, size));
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte bytes[], size_t size, fmi3FMUState *state)
{
    if (!instance) return fmi3Error;
    return status3(instance_deserialize(&INST->M, (const unsigned char *)bytes, size, state));
}

/* ---- derivatives ---- */
fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                        const fmi3ValueReference knowns[], size_t nKnowns,
                                        const fmi3Float64 seed[], size_t nSeed,
                                        fmi3Float64 sensitivity[], size_t nSensitivity)
{
#if PROVIDES_DIRECTIONAL_DERIVATIVE
    if (!allowed(instance, "fmi3GetDirectionalDerivative", IN_PHASE(PHASE_INITIALIZATION) | RUNNING_PHASES))
        return fmi3Error;
    if (nSeed != nKnowns || nSensitivity != nUnknowns) return no_arrays(instance, "fmi3GetDirectionalDerivative");
    return status3(instance_directional(&INST->M, unknowns, nUnknowns, knowns, nKnowns, seed, sensitivity));
#else
    (void)unknowns; (void)nUnknowns; (void)knowns; (void)nKnowns; (void)seed; (void)nSeed; (void)sensitivity;
    (void)nSensitivity;
    return unsupported(instance, "fmi3GetDirectionalDerivative (providesDirectionalDerivatives = false)");
#endif
}

fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                    const fmi3ValueReference knowns[], size_t nKnowns,
                                    const fmi3Float64 seed[], size_t nSeed,
                                    fmi3Float64 sensitivity[], size_t nSensitivity)
{
#if PROVIDES_ADJOINT_DERIVATIVE
    if (!allowed(instance, "fmi3GetAdjointDerivative", IN_PHASE(PHASE_INITIALIZATION) | RUNNING_PHASES))
        return fmi3Error;
    if (nSeed != nUnknowns || nSensitivity != nKnowns) return no_arrays(instance, "fmi3GetAdjointDerivative");
    return status3(instance_adjoint(&INST->M, unknowns, nUnknowns, knowns, nKnowns, seed, sensitivity));
#else
    (void)unknowns; (void)nUnknowns; (void)knowns; (void)nKnowns; (void)seed; (void)nSeed; (void)sensitivity;
    (void)nSensitivity;
    return unsupported(instance, "fmi3GetAdjointDerivative (providesAdjointDerivatives = false)");
#endif
}

/* ---- configuration mode and clocks: not used ---- */
fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance) { return unsupported(instance, "fmi3EnterConfigurationMode"); }
fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance) { return unsupported(instance, "fmi3ExitConfigurationMode"); }

fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                  fmi3Float64 intervals[], fmi3IntervalQualifier qualifiers[])
{ (void)intervals; (void)qualifiers; return no_variables(instance, "fmi3GetIntervalDecimal", nvr, vr); }
fmi3Status fmi3GetIntervalFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                   fmi3UInt64 counters[], fmi3UInt64 resolutions[], fmi3IntervalQualifier qualifiers[])
{ (void)counters; (void)resolutions; (void)qualifiers; return no_variables(instance, "fmi3GetIntervalFraction", nvr, vr); }
fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 shifts[])
{ (void)shifts; return no_variables(instance, "fmi3GetShiftDecimal", nvr, vr); }
fmi3Status fmi3GetShiftFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                fmi3UInt64 counters[], fmi3UInt64 resolutions[])
{ (void)counters; (void)resolutions; return no_variables(instance, "fmi3GetShiftFraction", nvr, vr); }
fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                  const fmi3Float64 intervals[])
{ (void)intervals; return no_variables(instance, "fmi3SetIntervalDecimal", nvr, vr); }
fmi3Status fmi3SetIntervalFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                   const fmi3UInt64 counters[], const fmi3UInt64 resolutions[])
{ (void)counters; (void)resolutions; return no_variables(instance, "fmi3SetIntervalFraction", nvr, vr); }
fmi3Status fmi3SetShiftDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const fmi3Float64 shifts[])
{ (void)shifts; return no_variables(instance, "fmi3SetShiftDecimal", nvr, vr); }
fmi3Status fmi3SetShiftFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                const fmi3UInt64 counters[], const fmi3UInt64 resolutions[])
{ (void)counters; (void)resolutions; return no_variables(instance, "fmi3SetShiftFraction", nvr, vr); }
fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance) { return instance ? fmi3OK : fmi3Error; }
fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clockReference, fmi3Float64 activationTime)
{ (void)clockReference; (void)activationTime; return unsupported(instance, "fmi3ActivateModelPartition"); }

/* ---- Model Exchange ---- */
fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation, fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged, fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime)
{
    int changed, defined;
    double next;
    Status s;
    if (!allowed(instance, "fmi3UpdateDiscreteStates", IN_PHASE(PHASE_EVENT))) return fmi3Error;
    s = instance_update_discrete(&INST->M, &changed, &defined, &next);
    INST->restored = 0;         /* the next time event is announced here */
    *discreteStatesNeedUpdate = fmi3False;
    *terminateSimulation = instance_terminated(&INST->M) ? fmi3True : fmi3False;
    *nominalsOfContinuousStatesChanged = fmi3False;
    *valuesOfContinuousStatesChanged = changed ? fmi3True : fmi3False;
    *nextEventTimeDefined = defined ? fmi3True : fmi3False;
    *nextEventTime = next;
    return status3(s);
}

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance)
{
    if (!allowed(instance, "fmi3EnterContinuousTimeMode", IN_PHASE(PHASE_EVENT))) return fmi3Error;
    INST->M.core.phase = PHASE_CONTINUOUS;
    return fmi3OK;
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation)
{
    int terminate, enter;
    Status s;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!allowed(instance, "fmi3CompletedIntegratorStep", IN_PHASE(PHASE_CONTINUOUS))) return fmi3Error;
    s = instance_completed_step(&INST->M, &enter, &terminate);
    /* after a restored state the importer may not know the next time event (it learns it only in
       event mode): the first completed step asks for event mode, where it is announced */
    *enterEventMode = enter || INST->restored ? fmi3True : fmi3False;
    INST->restored = 0;
    *terminateSimulation = terminate ? fmi3True : fmi3False;
    return status3(s);
}

fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time)
{
    if (!allowed(instance, "fmi3SetTime", IN_PHASE(PHASE_EVENT) | IN_PHASE(PHASE_CONTINUOUS))) return fmi3Error;
    return status3(fmu_set_time(&INST->M, time));
}

fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 x[], size_t nx)
{
    if (!allowed(instance, "fmi3SetContinuousStates", IN_PHASE(PHASE_CONTINUOUS) | IN_PHASE(PHASE_EVENT)))
        return fmi3Error;
    if (fmu_check_states(&INST->M, "fmi3SetContinuousStates", nx) != STATUS_OK) return fmi3Error;
    return status3(instance_set_states(&INST->M, x, nx));
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 derivatives[], size_t nx)
{
    if (!allowed(instance, "fmi3GetContinuousStateDerivatives", EVALUABLE_PHASES)) return fmi3Error;
    if (fmu_check_states(&INST->M, "fmi3GetContinuousStateDerivatives", nx) != STATUS_OK) return fmi3Error;
    return status3(instance_get_derivatives(&INST->M, derivatives, nx));
}

fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 eventIndicators[], size_t ni)
{
    if (!allowed(instance, "fmi3GetEventIndicators", EVALUABLE_PHASES)) return fmi3Error;
    if (fmu_check_indicators(&INST->M, "fmi3GetEventIndicators", ni) != STATUS_OK) return fmi3Error;
    return status3(instance_get_event_indicators(&INST->M, eventIndicators, ni));
}

fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 x[], size_t nx)
{
    if (!allowed(instance, "fmi3GetContinuousStates", EVALUABLE_PHASES)) return fmi3Error;
    if (fmu_check_states(&INST->M, "fmi3GetContinuousStates", nx) != STATUS_OK) return fmi3Error;
    return status3(instance_get_states(&INST->M, x, nx));
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[], size_t nx)
{
    if (!allowed(instance, "fmi3GetNominalsOfContinuousStates", ANY_PHASE)) return fmi3Error;
    if (fmu_check_states(&INST->M, "fmi3GetNominalsOfContinuousStates", nx) != STATUS_OK) return fmi3Error;
    fmu_nominals(nominals, nx);
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *nEventIndicators)
{
    if (!instance) return fmi3Error;
    *nEventIndicators = N_EVENT_INDICATORS;
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *nContinuousStates)
{
    if (!instance) return fmi3Error;
    *nContinuousStates = N_STATES;
    return fmi3OK;
}

/* ---- Co-Simulation ---- */
fmi3Status fmi3EnterStepMode(fmi3Instance instance)
{
    return unsupported(instance, "fmi3EnterStepMode (event mode is not used)");
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                    const fmi3Int32 orders[], fmi3Float64 values[], size_t nValues)
{
    (void)vr; (void)nvr; (void)orders; (void)values; (void)nValues;
    return unsupported(instance, "fmi3GetOutputDerivatives (maxOutputDerivativeOrder = 0)");
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint, fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentPoint, fmi3Boolean *eventHandlingNeeded,
                      fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime)
{
    Status s;
    double last;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!instance) return fmi3Error;
    if (INST->type != TYPE_CS) {
        model_log(&INST->M, STATUS_ERROR, LOG_ERROR, "fmi3DoStep: the instance is Model Exchange");
        return fmi3Error;
    }
    s = instance_do_step(&INST->M, currentCommunicationPoint, communicationStepSize, &last);
    *eventHandlingNeeded = fmi3False;
    *terminateSimulation = instance_terminated(&INST->M) ? fmi3True : fmi3False;
    *earlyReturn = fmi3False;
    *lastSuccessfulTime = last;
    return status3(s);
}

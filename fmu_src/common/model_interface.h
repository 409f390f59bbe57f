/*
 * The interface between every model and the shared code in common/: one FMI layer per FMI
 * version (fmi2_layer.c, fmi3_layer.c), the life cycle (fmu_life_cycle.c), the FMU states
 * (fmu_state.c), the steps all models take alike (fmu_instance.c) and the logging (fmu_log.c),
 * in the layout of the Modelica Reference-FMUs: the shared layer runs the life cycle and asks the
 * model for its part (the "from the model" hooks below). Each common source is compiled once per model
 * with the model's folder first on the include path, so "config.h", "model.h", "instance.h" and
 * "token.h" are that model's own (in an FMU's sources/ folder all files lie side by side).
 *
 * A model's folder holds
 *   config.h        the model identifier, value references, defaults and the capabilities below
 *   model.h/.c      the struct Model and the equations; model.h includes fmu_common.h
 *   instance.h/.c   the model's part of the life cycle (the hooks below), its events and its
 *                   continuous states; instance.h includes this header
 *   state_codec.c   the table of its serialized fields (state_fields.h) and its decoder
 *   modelDescription_fmi2.xml.in, modelDescription_fmi3.xml.in, CMakeLists.txt (add_fmu)
 *
 * Capabilities (config.h), each matching the modelDescription templates:
 *   MODEL_IDENTIFIER_STRING          the modelIdentifier, as a string
 *   N_STATES, N_EVENT_INDICATORS     numbers of continuous states and event indicators (0 allowed)
 *   PROVIDES_DIRECTIONAL_DERIVATIVE  1: the model has instance_directional;
 *                                    0: the layers answer that the FMU does not support it
 *   PROVIDES_ADJOINT_DERIVATIVE      the same for instance_adjoint (FMI 3)
 *   FMI2_USES_MEMORY_CALLBACKS       1: under FMI 2, memory comes from the importer's allocateMemory
 *                                    and freeMemory; 0: from calloc/free (canNotUseMemoryManagementFunctions)
 *   FMI3_INTEGER_BITS                64 or 32: the FMI 3 type (Int64, Int32) of the model's integers
 *   HAS_BOOLEANS                     1: the model has model_get_bool / model_set_bool (optional)
 *   STATE_NOMINALS                   {...}: the N_STATES nominals (optional; else 1.0)
 *
 * The struct Model has the member FmuCore core (fmu_common.h), which the shared code reads and
 * writes (phase, time, start time, logging); the rest of Model is the model's own.
 *
 * Every model's instance.c includes this header (through instance.h), so the compiler checks that
 * the model's definitions have these signatures.
 */
#ifndef FMU_MODEL_INTERFACE_H
#define FMU_MODEL_INTERFACE_H

#include <stddef.h>
#include "model.h"

/* ---- from model.c ---- */

/* Every variable by value reference; integers (enumerations, counts) are int. Error with a message
   for an unknown reference, a value out of range or a variable that may not be set now. */
Status model_get_real(Model *M, unsigned vr, double *value);
Status model_set_real(Model *M, unsigned vr, double value);
Status model_get_int(Model *M, unsigned vr, int *value);
Status model_set_int(Model *M, unsigned vr, int value);
#if defined(HAS_BOOLEANS) && HAS_BOOLEANS
Status model_get_bool(Model *M, unsigned vr, int *value);
Status model_set_bool(Model *M, unsigned vr, int value);
#endif

/* A printf-like message in a category (LOG_*), through M->core.log_sink if the category is in
   M->core.log_mask (common/fmu_log.c, for every model). */
void model_log(const Model *M, Status status, unsigned category, const char *fmt, ...);

/* ---- from state_codec.c: what an FMU state (a snapshot) holds; fmu_state.c does the rest ---- */

/* Size of a snapshot in memory, and of a serialized one, in bytes (the same for every state). */
size_t state_snapshot_size(void);
size_t state_size(void);

/* M into a snapshot, with M->core's phase and time. */
void state_capture(const Model *M, void *snapshot);

/* A snapshot into M: its phase and time too, the instance's logging and memory kept; nothing
   changes on an Error (with a message). */
Status state_apply(Model *M, const void *snapshot);

/* Write a snapshot into buf (state_size() bytes), with token. */
void state_encode(const void *snapshot, const char *token, unsigned char *buf);

/* Read size bytes from state_encode into a snapshot; Error with a message if they are not one. */
Status state_decode(const Model *M, const char *token, const unsigned char *bytes, size_t size, void *snapshot);

/* ---- from the model: its part of the life cycle (common/fmu_life_cycle.c calls them) ---- */

/* The default values (start values) of every variable: at instantiation and at reset (the shared
   code keeps logging and memory). */
void model_defaults(Model *M);

/* Free what the model allocated (before the instance is freed). */
void model_release(Model *M);

/* Entering initialization, M->core.time and start_time already at the start time: the model's
   states to their start; the importer's relative tolerance, to be used when tolerance_defined. */
void model_enter_initialization(Model *M, int tolerance_defined, double tolerance);

/* Leaving initialization (M->core.phase already the next one): check and prepare the parameters;
   Error with a message when they are inconsistent (the instance then goes to the error phase). */
Status model_exit_initialization(Model *M);

/* Co-Simulation: advance from current_time (== M->core.time) by step (> 0, checked); on OK the
   shared code puts M->core.time on the exact communication point, else M->core.time is the last
   time reached. */
Status model_do_step(Model *M, double current_time, double step);

#if PROVIDES_DIRECTIONAL_DERIVATIVE || PROVIDES_ADJOINT_DERIVATIVE
/* Partial derivative of a real unknown with respect to a known, at the current point; Error with
   a message for a pair the model does not provide (instance_directional and instance_adjoint of
   fmu_derivatives.c are sums of these). */
Status model_partial(Model *M, unsigned unknown, unsigned known, double *value);
#endif

/* ---- common/fmu_life_cycle.c: life cycle ---- */

/* Once, right after the instance is allocated (zeroed): the default values; alloc/dealloc/env are
   the memory functions for FMU states and the model's own allocations (kept in M->core). */
void instance_init(Model *M, AllocFn alloc, FreeFn dealloc, void *mem_env);

/* Once, before the instance is freed: free what the model allocated. */
void instance_release(Model *M);

/* Enter initialization at start_time (finite: checked by the layer); the tolerance is the
   importer's relative tolerance, to be used when tolerance_defined. Sets M->core.phase. */
void instance_enter_initialization(Model *M, double start_time, int tolerance_defined, double tolerance);

/* Leave initialization for next_phase (PHASE_STEP for Co-Simulation, PHASE_EVENT for Model
   Exchange): check and prepare the parameters. Sets M->core.phase (PHASE_ERROR if the model says so). */
Status instance_exit_initialization(Model *M, LifePhase next_phase);

/* Back to the instantiated phase with default values; logging and memory are kept. */
void instance_reset(Model *M);

/* Co-Simulation: one step from current_time over step; *last_time receives the last time reached
   (also on an error). fmu_check_step does the checks every model makes; Error once the model has
   ended the simulation. */
Status instance_do_step(Model *M, double current_time, double step, double *last_time);

/* ---- from instance.c: the model's events and continuous states ---- */

/* Nonzero once the model has ended the simulation (terminateSimulation, fmi2Terminated). */
int instance_terminated(const Model *M);

/* Model Exchange */

/* Event mode: handle the events due at M->core.time; *states_changed when the continuous states
   were changed or the right-hand side changed its form (a solver must restart), *next_defined and
   *next_time for the next time event. Discard (with a message) when the simulation cannot go on. */
Status instance_update_discrete(Model *M, int *states_changed, int *next_defined, double *next_time);

/* After an accepted integrator step: *enter_event when an event is due that the importer did not
   stop for (a time event it stepped onto or past: the FMU asks for event mode itself); *terminate,
   and a Discard with a message, when the simulation cannot go on. */
Status instance_completed_step(Model *M, int *enter_event, int *terminate);

/* Continuous states, their derivatives and the event indicators; the layers have checked that
   n is N_STATES (N_EVENT_INDICATORS). When N_STATES (N_EVENT_INDICATORS) is 0, fmu_instance.c
   provides these and the model does not. */
Status instance_get_states(Model *M, double *x, size_t n);
Status instance_set_states(Model *M, const double *x, size_t n);      /* Error on a non-finite value */
Status instance_get_derivatives(Model *M, double *dx, size_t n);
Status instance_get_event_indicators(Model *M, double *z, size_t n);

/* ---- common/fmu_derivatives.c (only when PROVIDES_DIRECTIONAL_DERIVATIVE /
   PROVIDES_ADJOINT_DERIVATIVE), from model_partial ---- */

/* out = J seed (n_unknowns values) and out = J^T seed (n_knowns values), J the partial derivatives
   of the unknowns with respect to the knowns at the current point. */
Status instance_directional(Model *M, const unsigned *unknowns, size_t n_unknowns,
                            const unsigned *knowns, size_t n_knowns,
                            const double *seed, double *out);
Status instance_adjoint(Model *M, const unsigned *unknowns, size_t n_unknowns,
                        const unsigned *knowns, size_t n_knowns,
                        const double *seed, double *out);

/* ---- FMU state: common/fmu_state.c, on the model's state_codec.c ---- */

/* Copy M's state into *state (allocated when *state is NULL, else reused). */
Status instance_get_state(Model *M, void **state);

/* Restore M from a state made by instance_get_state, with the life-cycle phase it was taken in
   (the layer then maps it onto the instance's interface: fmu_adopt_phase); nothing changes on an
   Error. */
Status instance_set_state(Model *M, const void *state);

/* Free a state from instance_get_state or instance_deserialize; *state becomes NULL. */
Status instance_free_state(Model *M, void **state);

/* Decode size bytes from state_encode into *state (allocated when NULL); on an Error (with a
   message) *state is unchanged. */
Status instance_deserialize(Model *M, const unsigned char *bytes, size_t size, void **state);

#endif

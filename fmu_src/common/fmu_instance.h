/*
 * The instance steps every model takes the same way, for the FMI layers and the shared life cycle
 * (fmu_instance.c; compiled per model, on the model's Model, see model_interface.h): the checks of
 * the calling sequence and of the arguments, the logging categories and the nominals.
 */
#ifndef FMU_INSTANCE_H
#define FMU_INSTANCE_H

#include <stddef.h>
#include "model_interface.h"

/* Sets of life-cycle phases, for fmu_allowed. */
#define IN_PHASE(p) (1u << (p))
#define ANY_PHASE (IN_PHASE(PHASE_INSTANTIATED) | IN_PHASE(PHASE_INITIALIZATION) | IN_PHASE(PHASE_STEP) | \
                   IN_PHASE(PHASE_EVENT) | IN_PHASE(PHASE_CONTINUOUS) | IN_PHASE(PHASE_TERMINATED) | \
                   IN_PHASE(PHASE_ERROR))
#define RUNNING_PHASES (IN_PHASE(PHASE_STEP) | IN_PHASE(PHASE_EVENT) | IN_PHASE(PHASE_CONTINUOUS))
#define SETTABLE_PHASES (IN_PHASE(PHASE_INSTANTIATED) | IN_PHASE(PHASE_INITIALIZATION) | RUNNING_PHASES)
#define EVALUABLE_PHASES (IN_PHASE(PHASE_INITIALIZATION) | RUNNING_PHASES | IN_PHASE(PHASE_TERMINATED))

/* After instance_init: the instance's name and log sink, all categories or only the status ones
   logged, phase instantiated. */
void fmu_attach(Model *M, const char *name, LogSink sink, void *env, int logging_on);

/* The calling-sequence check: nonzero when M is in one of phases, else 0 and "<fn>: not allowed
   in the current state". */
int fmu_allowed(Model *M, const char *fn, unsigned phases);

/* Error with "<fn>: not supported by this FMU". */
Status fmu_unsupported(Model *M, const char *fn);

/* For a type the model has no variables of: OK for n == 0, else Error naming vr[0]. */
Status fmu_no_variables(Model *M, const char *fn, size_t n, const unsigned vr[]);

/* Error with a message unless n is N_STATES (N_EVENT_INDICATORS). */
Status fmu_check_states(Model *M, const char *fn, size_t n);
Status fmu_check_indicators(Model *M, const char *fn, size_t n);

/* A value about to be set: Error with "set: <name> = <value> is not a finite number" or "... is
   outside its range [min, max]", else OK. */
Status fmu_check_value(const Model *M, const char *name, double value, double min, double max);

/* Error with a message unless the start time is finite. */
Status fmu_check_start_time(Model *M, const char *fn, double start_time);

/* Co-Simulation: Error with a message unless M is in step mode, step is positive and finite and
   current_time is M->core.time (to 1e-9 relative). */
Status fmu_check_step(Model *M, double current_time, double step);

/* setDebugLogging: enable/disable the named categories (all when n == 0); Error on an unknown name. */
Status fmu_set_logging(Model *M, int on, size_t n, const char *const categories[]);

/* Model Exchange setTime: Error unless t is finite. */
Status fmu_set_time(Model *M, double t);

/* After a state was set: a running phase becomes the one of this instance's interface (step mode
   for Co-Simulation; event mode for Model Exchange from a Co-Simulation state). So a state taken
   after initialization resumes in a fresh instance whether it is set before or after initialization. */
void fmu_adopt_phase(Model *M, int co_simulation);

/* Nominals of the continuous states (STATE_NOMINALS of config.h, else 1). */
void fmu_nominals(double *x, size_t n);

/* serializeFMUState (fmu_state.c, beside the registry it asks): state_encode into bytes, after
   checking the arguments and that state is one of M's. */
Status fmu_serialize(Model *M, const void *state, unsigned char *bytes, size_t size);

#endif

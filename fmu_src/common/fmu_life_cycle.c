/*
 * The life cycle every model goes through the same way (model_interface.h, "from instance.c ...
 * life cycle"): instantiate, initialize, step, reset, free. The phases and the time are set here;
 * the model is asked only for its part (model_defaults, model_enter_initialization,
 * model_exit_initialization, model_do_step, model_release), as the Modelica Reference-FMUs keep
 * the life cycle in their shared layer and ask the model for its start values and its equations.
 */
#include "fmu_instance.h"

void instance_init(Model *M, AllocFn alloc, FreeFn dealloc, void *mem_env)
{
    M->core.alloc = alloc;
    M->core.dealloc = dealloc;
    M->core.mem_env = mem_env;
    model_defaults(M);
}

void instance_release(Model *M)
{
    model_release(M);
}

void instance_enter_initialization(Model *M, double start_time, int tolerance_defined, double tolerance)
{
    M->core.start_time = start_time;
    M->core.time = start_time;
    model_enter_initialization(M, tolerance_defined, tolerance);
    M->core.phase = PHASE_INITIALIZATION;
}

Status instance_exit_initialization(Model *M, LifePhase next_phase)
{
    M->core.phase = next_phase;
    if (model_exit_initialization(M) == STATUS_OK) return STATUS_OK;
    M->core.phase = PHASE_ERROR;
    model_log(M, STATUS_ERROR, LOG_ERROR, "exitInitializationMode: the parameters are inconsistent (see above)");
    return STATUS_ERROR;
}

Status instance_do_step(Model *M, double current_time, double step, double *last_time)
{
    Status s;
    *last_time = M->core.time;
    if (M->core.phase == PHASE_STEP && instance_terminated(M)) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "doStep: the simulation ended at t = %.9g s (the model's Discard "
                  "then says why); reset the FMU", M->core.time);
        return STATUS_ERROR;
    }
    if (fmu_check_step(M, current_time, step) != STATUS_OK) return STATUS_ERROR;
    s = model_do_step(M, current_time, step);
    if (s == STATUS_OK) M->core.time = current_time + step;   /* exact communication point */
    *last_time = M->core.time;
    return s;
}

void instance_reset(Model *M)
{
    FmuCore keep = M->core;
    model_defaults(M);
    fmu_core_keep_host(&M->core, &keep);
    M->core.phase = PHASE_INSTANTIATED;
    model_log(M, STATUS_OK, LOG_CALLS, "reset: back to the default values");
}

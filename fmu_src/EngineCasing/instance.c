/* EngineCasing: version-independent instance operations (common/model_interface.h). */
#include "instance.h"
#include "fmu_instance.h"

/* The multisine table and the FMU states come from alloc/dealloc (the importer's under FMI 2). */
void instance_init(Model *M, AllocFn alloc, FreeFn dealloc, void *mem_env)
{
    model_defaults(M);
    M->core.alloc = alloc;
    M->core.dealloc = dealloc;
    M->core.mem_env = mem_env;
}

void instance_release(Model *M)
{
    model_release(M);
}

/* The outputs are a function of time: the tolerance is not used. */
void instance_enter_initialization(Model *M, double start_time, int tolerance_defined, double tolerance)
{
    (void)tolerance_defined; (void)tolerance;
    M->core.start_time = start_time;
    M->core.time = start_time;
    M->cache_ok = 0;
    M->core.phase = PHASE_INITIALIZATION;
    model_log(M, STATUS_OK, LOG_CALLS, "enterInitializationMode: start time %.17g s", start_time);
}

Status instance_exit_initialization(Model *M, LifePhase next_phase)
{
    const Parameters *p = &M->p;
    if (model_prepare(M) != STATUS_OK) {
        M->core.phase = PHASE_ERROR;
        model_log(M, STATUS_ERROR, LOG_ERROR, "exitInitializationMode: the parameters are inconsistent (see above)");
        return STATUS_ERROR;
    }
    M->core.phase = next_phase;
    model_log(M, STATUS_OK, LOG_EVENTS,
              "shaft: %.9g Hz until %.9g s, %s at %.9g Hz/s to %.9g Hz, reached at %.9g s; "
              "noise: %d components in [%.9g, %.9g] Hz, rms %.9g m/s2, seed %d",
              p->f_shaft_start, p->run_up_start, M->sweep_sign < 0.0 ? "run-down" : "run-up", p->run_up_rate,
              p->f_shaft_stop, p->run_up_start + M->ramp_duration, M->noise_n, p->noise_f_low, p->noise_f_high,
              p->noise_rms, p->seed);
    return STATUS_OK;
}

Status instance_do_step(Model *M, double current_time, double step, double *last_time)
{
    *last_time = M->core.time;
    if (fmu_check_step(M, current_time, step) != STATUS_OK) return STATUS_ERROR;
    M->core.time = current_time + step;   /* exact: the outputs are a function of time */
    *last_time = M->core.time;
    model_log(M, STATUS_OK, LOG_CALLS, "doStep: %.17g s + %.17g s", current_time, step);
    return STATUS_OK;
}

/* ---- Model Exchange: no states, no events, the simulation never has to end ---- */
Status instance_update_discrete(Model *M, int *states_changed, int *next_defined, double *next_time)
{
    (void)M;
    *states_changed = 0;
    *next_defined = 0;
    *next_time = 0.0;
    return STATUS_OK;
}

Status instance_completed_step(Model *M, int *enter_event, int *terminate)
{
    (void)M;
    *enter_event = 0;
    *terminate = 0;
    return STATUS_OK;
}

int instance_terminated(const Model *M)
{
    (void)M;
    return 0;
}

void model_reset(Model *M)
{
    model_defaults(M);
    model_log(M, STATUS_OK, LOG_CALLS, "reset: back to the default parameters");
}

/* EngineCasing: the model's part of the instance (common/model_interface.h): the life-cycle hooks;
   no states, no events. */
#include "instance.h"

/* The model's part of the life cycle (common/fmu_life_cycle.c runs it); the multisine table and the
   FMU states come from M->core's memory functions (the importer's under FMI 2), model_release frees
   the table. The outputs are a function of time: the tolerance is not used. */
void model_enter_initialization(Model *M, int tolerance_defined, double tolerance)
{
    (void)tolerance_defined; (void)tolerance;
    M->cache_ok = 0;
    model_log(M, STATUS_OK, LOG_CALLS, "enterInitializationMode: start time %.17g s", M->core.start_time);
}

Status model_exit_initialization(Model *M)
{
    const Parameters *p = &M->p;
    if (model_prepare(M) != STATUS_OK) return STATUS_ERROR;
    model_log(M, STATUS_OK, LOG_EVENTS,
              "shaft: %.9g Hz until %.9g s, %s at %.9g Hz/s to %.9g Hz, reached at %.9g s; "
              "noise: %d components in [%.9g, %.9g] Hz, rms %.9g m/s2, seed %d",
              p->f_shaft_start, p->run_up_start, M->sweep_sign < 0.0 ? "run-down" : "run-up", p->run_up_rate,
              p->f_shaft_stop, p->run_up_start + M->ramp_duration, M->noise_n, p->noise_f_low, p->noise_f_high,
              p->noise_rms, p->seed);
    return STATUS_OK;
}

/* The outputs are a function of time: the shared code sets the time. */
Status model_do_step(Model *M, double current_time, double step)
{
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

/* ClampPipe: the model's part of the instance (common/model_interface.h): the life-cycle hooks, the
   events (drive periods, clearance kinks, escape) and the continuous states. */
#include <math.h>
#include "instance.h"
#include "integrator.h"

/* The model's part of the life cycle (common/fmu_life_cycle.c runs it). The memory functions serve
   the FMU states only (canNotUseMemoryManagementFunctions = "true": the FMI 2 layer hands calloc
   and free), so there is nothing to release. */
void model_release(Model *M)
{
    (void)M;
}

void model_enter_initialization(Model *M, int tolerance_defined, double tolerance)
{
    model_reset_states(M, M->core.start_time);
    if (tolerance_defined && tolerance > 0.0 && isfinite(tolerance))
        M->rel_tol = fmin(fmax(tolerance, 1e-13), 1e-2);
}

Status model_exit_initialization(Model *M)
{
    Status s = model_prepare(M);
    M->mode = model_mode_for(M, M->s[S_X], M->s[S_V]);
    return s;
}

/* The integrator's counts go to logCalls: what a step cost, for whoever tunes a tolerance. */
Status model_do_step(Model *M, double current_time, double step)
{
    IntegratorCounts n;
    Status s = integrator_advance(M, current_time + step, &n);
    model_log(M, STATUS_OK, LOG_CALLS, "doStep: %.17g s + %.17g s: %ld steps, %ld rejected, %ld kinks",
              current_time, step, n.steps, n.rejected, n.kinks);
    return s;
}

/* Nonzero when the drive-period boundary t_ev is due at time t (to 1e-12 relative). */
static int period_due(const Model *M, double t, double t_ev)
{
    return model_has_drive(M) && t >= t_ev - 1e-12 * fmax(1.0, fabs(t_ev));
}

Status instance_update_discrete(Model *M, int *states_changed, int *next_defined, double *next_time)
{
    double t_ev = model_next_time_event(M);
    long skipped = 0;
    Status s;
    *states_changed = 0;
    if (period_due(M, M->core.time, t_ev)) {
        model_latch_period(M);
        *states_changed = 1;
        /* an importer that stepped past whole periods (it ignored the announced time): the latch
           above took what was integrated; the boundaries already passed are skipped, so that the
           next time event announced lies ahead of the current time */
        while (period_due(M, M->core.time, model_next_time_event(M)) && skipped < 1000000L) {
            M->period += 1;
            skipped++;
        }
        if (skipped > 0)
            model_log(M, STATUS_OK, LOG_EVENTS, "t = %.12g s is %ld drive period(s) past the announced "
                      "time event %.12g s: those periods are skipped", M->core.time, skipped, t_ev);
    }
    if (M->spring == SPRING_CLEARANCE) {
        int mode = model_mode_for(M, M->s[S_X], M->s[S_V]);
        if (mode != M->mode) {
            model_log(M, STATUS_OK, LOG_EVENTS, "clearance kink at t = %.12g s: mode %d -> %d",
                      M->core.time, M->mode, mode);
            *states_changed = 1;   /* the right-hand side changed its form: a solver restarts */
        }
        M->mode = mode;
    }
    *next_defined = model_has_drive(M);
    *next_time = *next_defined ? model_next_time_event(M) : 0.0;
    /* the escape indicator z_escape = x_escape - |x| has crossed (located to the importer's
       tolerance, hence the margin) */
    s = model_check_escape(M, 1.0 - 1e-6);
    return s;
}

Status instance_get_states(Model *M, double *x, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) x[i] = M->s[i];
    return STATUS_OK;
}

Status instance_set_states(Model *M, const double *x, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        if (!isfinite(x[i])) {
            model_log(M, STATUS_ERROR, LOG_ERROR, "setContinuousStates: state %lu = %g is not finite",
                      (unsigned long)i, x[i]);
            return STATUS_ERROR;
        }
    }
    for (i = 0; i < n; i++) M->s[i] = x[i];
    return STATUS_OK;
}

Status instance_get_derivatives(Model *M, double *dx, size_t n)
{
    (void)n;
    model_derivatives(M, M->core.time, M->s, M->mode, dx);
    return STATUS_OK;
}

Status instance_get_event_indicators(Model *M, double *z, size_t n)
{
    (void)n;
    model_event_indicators(M, M->s, z);
    return STATUS_OK;
}

Status instance_completed_step(Model *M, int *enter_event, int *terminate)
{
    Status s = model_check_escape(M, 1.0);
    /* a drive-period boundary reached or passed without the importer stopping for it (it has no
       next event time, e.g. after restoring a state without an event iteration): ask for event mode */
    *enter_event = period_due(M, M->core.time, model_next_time_event(M));
    *terminate = s != STATUS_OK;
    return s;
}

int instance_terminated(const Model *M)
{
    return M->escaped;
}

/* ClampPipe: version-independent instance operations (common/model_interface.h). */
#include <math.h>
#include "instance.h"
#include "fmu_instance.h"
#include "integrator.h"

/* The memory functions serve the FMU states only (canNotUseMemoryManagementFunctions = "true":
   the FMI 2 layer hands calloc and free). */
void instance_init(Model *M, AllocFn alloc, FreeFn dealloc, void *mem_env)
{
    M->core.alloc = alloc;
    M->core.dealloc = dealloc;
    M->core.mem_env = mem_env;
    model_defaults(M);
}

void instance_release(Model *M)
{
    (void)M;
}

void instance_enter_initialization(Model *M, double start_time, int tolerance_defined, double tolerance)
{
    model_reset_states(M, start_time);
    if (tolerance_defined && tolerance > 0.0 && isfinite(tolerance))
        M->rel_tol = fmin(fmax(tolerance, 1e-13), 1e-2);
    M->core.phase = PHASE_INITIALIZATION;
}

Status instance_exit_initialization(Model *M, LifePhase next_phase)
{
    Status s;
    M->core.phase = next_phase;
    s = model_prepare(M);
    M->mode = model_mode_for(M, M->s[S_X], M->s[S_V]);
    return s;
}

Status instance_do_step(Model *M, double current_time, double step, double *last_time)
{
    Status s;
    *last_time = M->core.time;
    if (M->core.phase == PHASE_STEP && M->escaped) {
        model_log(M, STATUS_ERROR, LOG_ERROR,
                  "doStep: the simulation ended at t = %.9g s when the response escaped; reset the FMU",
                  M->core.time);
        return STATUS_ERROR;
    }
    if (fmu_check_step(M, current_time, step) != STATUS_OK) return STATUS_ERROR;
    s = integrator_advance(M, current_time + step);
    if (s == STATUS_OK) M->core.time = current_time + step;   /* exact communication point */
    *last_time = M->core.time;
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

Status instance_directional(Model *M, const unsigned *unknowns, size_t n_unknowns,
                            const unsigned *knowns, size_t n_knowns,
                            const double *seed, double *out)
{
    size_t i, j;
    double p;
    for (i = 0; i < n_unknowns; i++) {
        out[i] = 0.0;
        for (j = 0; j < n_knowns; j++) {
            if (model_partial(M, unknowns[i], knowns[j], &p) != STATUS_OK) return STATUS_ERROR;
            out[i] += p * seed[j];
        }
    }
    return STATUS_OK;
}

Status instance_adjoint(Model *M, const unsigned *unknowns, size_t n_unknowns,
                        const unsigned *knowns, size_t n_knowns,
                        const double *seed, double *out)
{
    size_t i, j;
    double p;
    for (j = 0; j < n_knowns; j++) {
        out[j] = 0.0;
        for (i = 0; i < n_unknowns; i++) {
            if (model_partial(M, unknowns[i], knowns[j], &p) != STATUS_OK) return STATUS_ERROR;
            out[j] += p * seed[i];
        }
    }
    return STATUS_OK;
}

void model_reset(Model *M)
{
    model_defaults(M);
}

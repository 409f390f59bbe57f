/* The instance steps every model takes the same way (see fmu_instance.h). */
#include <math.h>
#include "fmu_instance.h"

void fmu_attach(Model *M, const char *name, LogSink sink, void *env, int logging_on)
{
    M->core.log_sink = sink;
    M->core.log_env = env;
    M->core.instance_name = name;
    M->core.log_mask = logging_on ? LOG_ALL : (LOG_ERROR | LOG_DISCARD | LOG_WARNING | LOG_FATAL);
    M->core.phase = PHASE_INSTANTIATED;
}

int fmu_allowed(Model *M, const char *fn, unsigned phases)
{
    if (phases & IN_PHASE(M->core.phase)) return 1;
    model_log(M, STATUS_ERROR, LOG_ERROR, "%s: not allowed in the current state", fn);
    return 0;
}

Status fmu_unsupported(Model *M, const char *fn)
{
    model_log(M, STATUS_ERROR, LOG_ERROR, "%s: not supported by this FMU", fn);
    return STATUS_ERROR;
}

Status fmu_no_variables(Model *M, const char *fn, size_t n, const unsigned vr[])
{
    if (n == 0) return STATUS_OK;
    model_log(M, STATUS_ERROR, LOG_ERROR, "%s: the model has no variable of this type (value reference %u)",
              fn, vr ? vr[0] : 0u);
    return STATUS_ERROR;
}

static Status check_count(Model *M, const char *fn, size_t n, int expected, const char *what)
{
    if (n == (size_t)expected) return STATUS_OK;
    model_log(M, STATUS_ERROR, LOG_ERROR, "%s: %lu values given, the model has %d %s",
              fn, (unsigned long)n, expected, what);
    return STATUS_ERROR;
}

Status fmu_check_states(Model *M, const char *fn, size_t n)
{
    return check_count(M, fn, n, N_STATES, "continuous states");
}

Status fmu_check_indicators(Model *M, const char *fn, size_t n)
{
    return check_count(M, fn, n, N_EVENT_INDICATORS, "event indicators");
}

Status fmu_check_start_time(Model *M, const char *fn, double start_time)
{
    if (isfinite(start_time)) return STATUS_OK;
    model_log(M, STATUS_ERROR, LOG_ERROR, "%s: startTime = %g is not finite", fn, start_time);
    return STATUS_ERROR;
}

Status fmu_check_step(Model *M, double current_time, double step)
{
    double tol = 1e-9 * fmax(1.0, fabs(M->core.time));
    if (M->core.phase != PHASE_STEP) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "doStep: not in step mode (call exitInitializationMode first)");
        return STATUS_ERROR;
    }
    if (!isfinite(step) || step <= 0.0) {
        model_log(M, STATUS_ERROR, LOG_ERROR,
                  "doStep: communicationStepSize = %g s; it must be a positive finite number", step);
        return STATUS_ERROR;
    }
    if (!isfinite(current_time) || fabs(current_time - M->core.time) > tol) {
        model_log(M, STATUS_ERROR, LOG_ERROR,
                  "doStep: currentCommunicationPoint = %.12g s does not match the FMU's time %.12g s",
                  current_time, M->core.time);
        return STATUS_ERROR;
    }
    return STATUS_OK;
}

Status fmu_set_logging(Model *M, int on, size_t n, const char *const categories[])
{
    size_t i;
    unsigned bit, mask = 0;
    if (n == 0) {
        M->core.log_mask = on ? LOG_ALL : 0;
        return STATUS_OK;
    }
    for (i = 0; i < n; i++) {
        if (!fmu_log_category(categories[i], &bit)) {
            model_log(M, STATUS_ERROR, LOG_ERROR, "setDebugLogging: unknown log category '%s'",
                      categories[i] ? categories[i] : "(null)");
            return STATUS_ERROR;
        }
        mask |= bit;
    }
    if (on) M->core.log_mask |= mask; else M->core.log_mask &= ~mask;
    return STATUS_OK;
}

Status fmu_set_time(Model *M, double t)
{
    if (!isfinite(t)) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "setTime: time = %g is not finite", t);
        return STATUS_ERROR;
    }
    M->core.time = t;
    return STATUS_OK;
}

void fmu_adopt_phase(Model *M, int co_simulation)
{
    if (M->core.phase != PHASE_STEP && M->core.phase != PHASE_EVENT && M->core.phase != PHASE_CONTINUOUS) return;
    if (co_simulation) M->core.phase = PHASE_STEP;
    else if (M->core.phase == PHASE_STEP) M->core.phase = PHASE_EVENT;
}

void fmu_nominals(double *x, size_t n)
{
    size_t i;
#if defined(STATE_NOMINALS) && N_STATES > 0
    static const double nominal[N_STATES] = STATE_NOMINALS;
    for (i = 0; i < n; i++) x[i] = i < N_STATES ? nominal[i] : 1.0;
#else
    for (i = 0; i < n; i++) x[i] = 1.0;
#endif
}

/* A model without continuous states or event indicators has nothing to get or set: the layers
   have checked that n is 0. */
#if N_STATES == 0
Status instance_get_states(Model *M, double *x, size_t n) { (void)M; (void)x; (void)n; return STATUS_OK; }
Status instance_set_states(Model *M, const double *x, size_t n) { (void)M; (void)x; (void)n; return STATUS_OK; }
Status instance_get_derivatives(Model *M, double *dx, size_t n) { (void)M; (void)dx; (void)n; return STATUS_OK; }
#endif
#if N_EVENT_INDICATORS == 0
Status instance_get_event_indicators(Model *M, double *z, size_t n) { (void)M; (void)z; (void)n; return STATUS_OK; }
#endif

Status fmu_check_value(const Model *M, const char *name, double value, double min, double max)
{
    if (!isfinite(value)) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "set: %s = %g is not a finite number", name, value);
        return STATUS_ERROR;
    }
    if (value < min || value > max) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "set: %s = %.9g is outside its range [%g, %g]", name, value, min, max);
        return STATUS_ERROR;
    }
    return STATUS_OK;
}

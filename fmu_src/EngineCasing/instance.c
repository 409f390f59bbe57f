/* EngineCasing: version-independent instance operations (see instance.h). */
#include <math.h>
#include "instance.h"
#include "state_codec.h"
#include "token.h"

void instance_enter_initialization(Model *M, double start_time)
{
    M->start_time = start_time;
    M->time = start_time;
    M->cache_ok = 0;
    M->phase = PHASE_INITIALIZATION;
    model_log(M, STATUS_OK, LOG_CALLS, "enterInitializationMode: start time %.17g s", start_time);
}

Status instance_exit_initialization(Model *M, LifePhase next_phase)
{
    const Parameters *p = &M->p;
    if (model_prepare(M) != STATUS_OK) {
        M->phase = PHASE_ERROR;
        model_log(M, STATUS_ERROR, LOG_ERROR, "exitInitializationMode: the parameters are inconsistent (see above)");
        return STATUS_ERROR;
    }
    M->phase = next_phase;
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
    double tol = 1e-9 * fmax(1.0, fabs(M->time));
    *last_time = M->time;
    if (M->phase != PHASE_STEP) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "doStep: not in step mode (call exitInitializationMode first)");
        return STATUS_ERROR;
    }
    if (!isfinite(step) || step <= 0.0) {
        model_log(M, STATUS_ERROR, LOG_ERROR,
                  "doStep: communicationStepSize = %g s; it must be a positive finite number", step);
        return STATUS_ERROR;
    }
    if (!isfinite(current_time) || fabs(current_time - M->time) > tol) {
        model_log(M, STATUS_ERROR, LOG_ERROR,
                  "doStep: currentCommunicationPoint = %.12g s does not match the FMU's time %.12g s",
                  current_time, M->time);
        return STATUS_ERROR;
    }
    M->time = current_time + step;   /* exact: the outputs are a function of time */
    *last_time = M->time;
    model_log(M, STATUS_OK, LOG_CALLS, "doStep: %.17g s + %.17g s", current_time, step);
    return STATUS_OK;
}

Status instance_set_time(Model *M, double t)
{
    if (!isfinite(t)) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "setTime: time = %g is not finite", t);
        return STATUS_ERROR;
    }
    M->time = t;
    return STATUS_OK;
}

Status instance_check_states(Model *M, const char *fn, size_t n)
{
    if (n == N_STATES) return STATUS_OK;
    model_log(M, STATUS_ERROR, LOG_ERROR, "%s: %lu values given, the model has %d continuous states",
              fn, (unsigned long)n, N_STATES);
    return STATUS_ERROR;
}

Status instance_set_logging(Model *M, int on, size_t n, const char *const categories[])
{
    size_t i;
    unsigned bit, mask = 0;
    if (n == 0) {
        M->log_mask = on ? LOG_ALL : 0;
        return STATUS_OK;
    }
    for (i = 0; i < n; i++) {
        if (!model_log_category(categories[i], &bit)) {
            model_log(M, STATUS_ERROR, LOG_ERROR, "setDebugLogging: unknown log category '%s'",
                      categories[i] ? categories[i] : "(null)");
            return STATUS_ERROR;
        }
        mask |= bit;
    }
    if (on) M->log_mask |= mask; else M->log_mask &= ~mask;
    return STATUS_OK;
}

/* ---- FMU state ---- */
static Snapshot *new_snapshot(Model *M, void **state, const char *fn)
{
    Snapshot *S = *state ? (Snapshot *)*state : (Snapshot *)M->alloc(M->mem_env, 1, sizeof(Snapshot));
    if (!S) model_log(M, STATUS_ERROR, LOG_ERROR, "%s: out of memory", fn);
    return S;
}

Status instance_get_state(Model *M, void **state)
{
    Snapshot *S = new_snapshot(M, state, "getFMUState");
    if (!S) return STATUS_ERROR;
    S->p = M->p;
    S->time = M->time;
    S->start_time = M->start_time;
    *state = S;
    return STATUS_OK;
}

Status instance_set_state(Model *M, const void *state)
{
    const Snapshot *S = (const Snapshot *)state;
    int running = M->phase != PHASE_INSTANTIATED && M->phase != PHASE_INITIALIZATION;
    if (!S) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "setFMUState: the state is NULL");
        return STATUS_ERROR;
    }
    if (running && model_check(M, &S->p) != STATUS_OK) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "setFMUState: the state's parameters are inconsistent; nothing changed");
        return STATUS_ERROR;
    }
    M->p = S->p;
    M->time = S->time;
    M->start_time = S->start_time;
    M->prepared = 0;
    M->cache_ok = 0;
    return running ? model_prepare(M) : STATUS_OK;   /* the multisine table of the restored parameters */
}

void instance_free_state(Model *M, void **state)
{
    if (state && *state) M->dealloc(M->mem_env, *state);
    if (state) *state = NULL;
}

size_t instance_state_size(void)
{
    return state_size();
}

Status instance_serialize(Model *M, const void *state, unsigned char *bytes, size_t size)
{
    if (!state || !bytes || size < state_size()) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "serializeFMUState: NULL state or a buffer of %lu bytes (%lu needed)",
                  (unsigned long)size, (unsigned long)state_size());
        return STATUS_ERROR;
    }
    state_encode((const Snapshot *)state, INSTANTIATION_TOKEN, bytes);
    return STATUS_OK;
}

Status instance_deserialize(Model *M, const unsigned char *bytes, size_t size, void **state)
{
    Snapshot decoded, *S;
    if (state_decode(M, INSTANTIATION_TOKEN, bytes, size, &decoded) != STATUS_OK) return STATUS_ERROR;
    S = new_snapshot(M, state, "deserializeFMUState");
    if (!S) return STATUS_ERROR;
    *S = decoded;
    *state = S;
    return STATUS_OK;
}

void instance_reset(Model *M)
{
    model_defaults(M);
    M->phase = PHASE_INSTANTIATED;
    model_log(M, STATUS_OK, LOG_CALLS, "reset: back to the default parameters");
}

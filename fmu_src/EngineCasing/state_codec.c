/* EngineCasing: serialized FMU state (fields in state_codec.h, frame in common/state_frame.h). */
#include <math.h>
#include <string.h>
#include "state_codec.h"
#include "state_frame.h"

/* common/fmu_state.c: 1 when the handle is a live state of this binary (compared, never dereferenced). */
int fmu_state_is_registered(const void *state);

#define N_DOUBLES 14
#define N_INTS 3

static const StateFormat FORMAT = {"ECST", STATE_FORMAT_VERSION, 8 * N_DOUBLES + 4 * N_INTS};

size_t state_size(void)
{
    return state_frame_size(&FORMAT);
}

/* The fields, in serialized order. */
static void field_pointers(Snapshot *S, double *d[N_DOUBLES], int *n[N_INTS])
{
    Parameters *p = &S->p;
    int i = 0;
    d[i++] = &p->f_shaft_start; d[i++] = &p->f_shaft_stop; d[i++] = &p->run_up_rate; d[i++] = &p->run_up_start;
    d[i++] = &p->amp_1x; d[i++] = &p->amp_2x; d[i++] = &p->f_ref; d[i++] = &p->amplitude_exponent;
    d[i++] = &p->phase_2x; d[i++] = &p->noise_rms; d[i++] = &p->noise_f_low; d[i++] = &p->noise_f_high;
    d[i++] = &S->time; d[i++] = &S->start_time;
    n[0] = &p->noise_components; n[1] = &p->seed; n[2] = &S->phase;
}

void state_encode(const void *state, const char *token, unsigned char *buf)
{
    Snapshot copy;
    double *d[N_DOUBLES];
    int *n[N_INTS];
    unsigned char *p;
    int i;
    if (!fmu_state_is_registered(state)) {     /* a handle this FMU did not make: never read it; the zeros */
        memset(buf, 0, state_size());          /* written are no state, which deserializeFMUState refuses */
        return;
    }
    copy = *(const Snapshot *)state;
    p = state_frame_open(&FORMAT, token, buf);
    field_pointers(&copy, d, n);
    for (i = 0; i < N_DOUBLES; i++, p += 8) state_put_f64(p, *d[i]);
    for (i = 0; i < N_INTS; i++, p += 4) state_put_u32(p, (uint32_t)*n[i]);
    state_frame_seal(&FORMAT, buf);
}

size_t state_snapshot_size(void)
{
    return sizeof(Snapshot);
}

void state_capture(const Model *M, void *snapshot)
{
    Snapshot *S = (Snapshot *)snapshot;
    S->p = M->p;
    S->time = M->core.time;
    S->start_time = M->core.start_time;
    S->phase = (int)M->core.phase;
}

Status state_apply(Model *M, const void *snapshot)
{
    const Snapshot *S = (const Snapshot *)snapshot;
    int running = S->phase != PHASE_INSTANTIATED && S->phase != PHASE_INITIALIZATION;
    if (running && model_check(M, &S->p) != STATUS_OK) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "setFMUState: the state's parameters are inconsistent; nothing changed");
        return STATUS_ERROR;
    }
    M->p = S->p;
    M->core.time = S->time;
    M->core.start_time = S->start_time;
    M->core.phase = (LifePhase)S->phase;    /* the FMI layer maps it onto the instance's interface */
    M->prepared = 0;
    M->cache_ok = 0;
    return running ? model_prepare(M) : STATUS_OK;   /* the multisine table of the restored parameters */
}

Status state_decode(const Model *M, const char *token, const unsigned char *buf, size_t size, void *snapshot)
{
    double *d[N_DOUBLES];
    int *n[N_INTS];
    const unsigned char *p = state_frame_check(M, &FORMAT, token, buf, size);
    Snapshot copy;
    int i;
    if (!p) return STATUS_ERROR;
    memset(&copy, 0, sizeof(copy));
    field_pointers(&copy, d, n);
    for (i = 0; i < N_DOUBLES; i++, p += 8) *d[i] = state_get_f64(p);
    for (i = 0; i < N_INTS; i++, p += 4) *n[i] = (int)state_get_u32(p);
    if (!isfinite(copy.time) || !isfinite(copy.start_time) || model_check(M, &copy.p) != STATUS_OK ||
        copy.phase < PHASE_INSTANTIATED || copy.phase > PHASE_TERMINATED) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "state: the decoded values are inconsistent");
        return STATUS_ERROR;
    }
    *(Snapshot *)snapshot = copy;
    return STATUS_OK;
}

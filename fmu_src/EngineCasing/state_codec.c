/* EngineCasing: serialized FMU state (fields in state_codec.h, frame in common/state_frame.h, the table's
   walkers in common/state_fields.h). */
#include <math.h>
#include <string.h>
#include "state_codec.h"
#include "state_fields.h"
#include "state_frame.h"

/* Every field, in serialized order: its type and where it lies in a Snapshot. */
#define PARAMETER(type, member) {type, offsetof(Snapshot, p) + offsetof(Parameters, member)}
static const StateField FIELDS[] = {
    PARAMETER(FIELD_F64, f_shaft_start), PARAMETER(FIELD_F64, f_shaft_stop), PARAMETER(FIELD_F64, run_up_rate),
    PARAMETER(FIELD_F64, run_up_start), PARAMETER(FIELD_F64, amp_1x), PARAMETER(FIELD_F64, amp_2x),
    PARAMETER(FIELD_F64, f_ref), PARAMETER(FIELD_F64, amplitude_exponent), PARAMETER(FIELD_F64, phase_2x),
    PARAMETER(FIELD_F64, noise_rms), PARAMETER(FIELD_F64, noise_f_low), PARAMETER(FIELD_F64, noise_f_high),
    {FIELD_F64, offsetof(Snapshot, time)}, {FIELD_F64, offsetof(Snapshot, start_time)},
    PARAMETER(FIELD_INT, noise_components), PARAMETER(FIELD_INT, seed), {FIELD_INT, offsetof(Snapshot, phase)},
};
#define N_FIELDS (sizeof(FIELDS) / sizeof(FIELDS[0]))

static StateFormat format(void)
{
    StateFormat f = {"ECST", STATE_FORMAT_VERSION, 0};
    f.fields = state_fields_bytes(FIELDS, N_FIELDS);
    return f;
}

size_t state_size(void)
{
    StateFormat f = format();
    return state_frame_size(&f);
}

/* state is one of this instance's (fmu_serialize has asked the registry). */
void state_encode(const void *state, const char *token, unsigned char *buf)
{
    StateFormat f = format();
    state_fields_put(FIELDS, N_FIELDS, state, state_frame_open(&f, token, buf));
    state_frame_seal(&f, buf);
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
    StateFormat f = format();
    const unsigned char *p = state_frame_check(M, &f, token, buf, size);
    Snapshot copy;
    if (!p) return STATUS_ERROR;
    memset(&copy, 0, sizeof(copy));
    state_fields_get(FIELDS, N_FIELDS, p, &copy);
    if (!isfinite(copy.time) || !isfinite(copy.start_time) || model_check(M, &copy.p) != STATUS_OK ||
        copy.phase < PHASE_INSTANTIATED || copy.phase > PHASE_TERMINATED) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "state: the decoded values are inconsistent");
        return STATUS_ERROR;
    }
    *(Snapshot *)snapshot = copy;
    return STATUS_OK;
}

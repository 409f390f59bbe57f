/* ClampPipe: serialized FMU state (fields in state_codec.h, frame in common/state_frame.h, the table's
   walkers in common/state_fields.h). */
#include "state_codec.h"
#include "state_fields.h"
#include "state_frame.h"

/* Every field, in serialized order: its type and where it lies in a Model. */
#define F64(member) {FIELD_F64, offsetof(Model, member)}
#define STATE(i) {FIELD_F64, offsetof(Model, s) + (i) * sizeof(double)}

static const StateField FIELDS[] = {
    F64(m), F64(k), F64(c), F64(b), F64(gap), F64(torque), F64(F0), F64(f_exc), F64(amp_g),
    F64(f_start), F64(f_stop), F64(sweep_rate), F64(g_n), F64(F_c), F64(v_eps),
    F64(F_in), F64(a_base_in), F64(core.time), F64(core.start_time),
    STATE(S_X), STATE(S_V), STATE(S_QXC), STATE(S_QXS), STATE(S_QAC), STATE(S_QAS), STATE(S_QFC), STATE(S_QFS),
    F64(amp_x), F64(amp_a), F64(amp_F), F64(phase_x), F64(rel_tol), F64(h_next), F64(x_scale),
    F64(drive_t0), F64(drive_cycles0),
    {FIELD_INT, offsetof(Model, spring)}, {FIELD_INT, offsetof(Model, excitation)},
    {FIELD_INT, offsetof(Model, mode)}, {FIELD_INT, offsetof(Model, escaped)},
    {FIELD_PHASE, offsetof(Model, core.phase)}, {FIELD_LONG, offsetof(Model, period)},
};
#define N_FIELDS (sizeof(FIELDS) / sizeof(FIELDS[0]))

/* the table lists every state: a compile error if N_STATES changes without it */
typedef char states_are_listed[N_STATES == 8 ? 1 : -1];

static StateFormat format(void)
{
    StateFormat f = {"CPST", STATE_FORMAT_VERSION, 0};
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
    return sizeof(Model);
}

/* A snapshot is a copy of the whole Model; applying it keeps the instance's logging and memory. */
void state_capture(const Model *M, void *snapshot)
{
    *(Model *)snapshot = *M;
}

Status state_apply(Model *M, const void *snapshot)
{
    FmuCore keep = M->core;
    *M = *(const Model *)snapshot;
    fmu_core_keep_host(&M->core, &keep);
    return STATUS_OK;
}

Status state_decode(const Model *M, const char *token, const unsigned char *buf, size_t size, void *snapshot)
{
    StateFormat f = format();
    const unsigned char *p = state_frame_check(M, &f, token, buf, size);
    Model copy;
    size_t bad;
    int mode;
    if (!p) return STATUS_ERROR;
    copy = *M;
    state_fields_get(FIELDS, N_FIELDS, p, &copy);
    bad = state_fields_nonfinite(FIELDS, N_FIELDS, &copy);   /* NaN or infinite values would answer NaN */
    if (bad < N_FIELDS) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "state: field %lu of the state is not a finite number",
                  (unsigned long)bad);
        return STATUS_ERROR;
    }
    if (copy.spring < 1 || copy.spring > 3 || copy.excitation < 1 || copy.excitation > 4 || !(copy.m > 0.0) ||
        copy.mode < -1 || copy.mode > 1 || (unsigned)copy.core.phase > (unsigned)PHASE_TERMINATED) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "state: the decoded values are inconsistent");
        return STATUS_ERROR;
    }
    mode = copy.mode;
    model_prepare(&copy);
    copy.mode = mode;             /* model_prepare re-derives the clearance mode from x: keep the stored one */
    *(Model *)snapshot = copy;
    return STATUS_OK;
}

/* ClampPipe: serialized FMU state (fields in state_codec.h, frame in common/state_frame.h). */
#include <math.h>
#include <string.h>
#include "state_codec.h"
#include "state_frame.h"

/* common/fmu_state.c: 1 when the handle is a live state of this binary (compared, never dereferenced). */
int fmu_state_is_registered(const void *state);

/* One table gives every field, in serialized order: its type and where it lies in a Model. */
typedef enum { FIELD_F64, FIELD_INT, FIELD_PHASE, FIELD_LONG } FieldType;

typedef struct {
    FieldType type;
    size_t offset;
} Field;

#define F64(member) {FIELD_F64, offsetof(Model, member)}
#define STATE(i) {FIELD_F64, offsetof(Model, s) + (i) * sizeof(double)}

static const Field FIELDS[] = {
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
    size_t i;
    for (i = 0; i < N_FIELDS; i++) f.fields += FIELDS[i].type == FIELD_F64 ? 8 : 4;
    return f;
}

size_t state_size(void)
{
    StateFormat f = format();
    return state_frame_size(&f);
}

void state_encode(const void *state, const char *token, unsigned char *buf)
{
    const unsigned char *M = (const unsigned char *)state;
    StateFormat f = format();
    unsigned char *p;
    size_t i;
    if (!fmu_state_is_registered(state)) {     /* a handle this FMU did not make: never read it; the zeros */
        memset(buf, 0, state_frame_size(&f));  /* written are no state, which deserializeFMUState refuses */
        return;
    }
    p = state_frame_open(&f, token, buf);
    for (i = 0; i < N_FIELDS; i++) {
        const void *at = M + FIELDS[i].offset;
        switch (FIELDS[i].type) {
        case FIELD_F64: state_put_f64(p, *(const double *)at); p += 8; break;
        case FIELD_INT: state_put_u32(p, (uint32_t)*(const int *)at); p += 4; break;
        case FIELD_PHASE: state_put_u32(p, (uint32_t)*(const LifePhase *)at); p += 4; break;
        case FIELD_LONG: state_put_u32(p, (uint32_t)*(const long *)at); p += 4; break;
        }
    }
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
    unsigned char *base = (unsigned char *)&copy;
    uint32_t phase = 0;
    size_t i;
    int mode;
    if (!p) return STATUS_ERROR;
    copy = *M;
    for (i = 0; i < N_FIELDS; i++) {
        void *at = base + FIELDS[i].offset;
        switch (FIELDS[i].type) {
        case FIELD_F64: *(double *)at = state_get_f64(p); p += 8; break;
        case FIELD_INT: *(int *)at = (int)state_get_u32(p); p += 4; break;
        case FIELD_PHASE: phase = state_get_u32(p); p += 4; break;
        case FIELD_LONG: *(long *)at = (long)state_get_u32(p); p += 4; break;
        }
    }
    for (i = 0; i < N_FIELDS; i++)           /* a state with NaN or infinite values would answer NaN */
        if (FIELDS[i].type == FIELD_F64 && !isfinite(*(const double *)(base + FIELDS[i].offset))) {
            model_log(M, STATUS_ERROR, LOG_ERROR, "state: field %lu of the state is not a finite number",
                      (unsigned long)i);
            return STATUS_ERROR;
        }
    if (copy.spring < 1 || copy.spring > 3 || copy.excitation < 1 || copy.excitation > 4 || !(copy.m > 0.0) ||
        copy.mode < -1 || copy.mode > 1 || phase > (uint32_t)PHASE_TERMINATED) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "state: the decoded values are inconsistent");
        return STATUS_ERROR;
    }
    copy.core.phase = (LifePhase)phase;
    mode = copy.mode;
    model_prepare(&copy);
    copy.mode = mode;             /* model_prepare re-derives the clearance mode from x: keep the stored one */
    *(Model *)snapshot = copy;
    return STATUS_OK;
}

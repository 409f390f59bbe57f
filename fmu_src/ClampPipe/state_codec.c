/* ClampPipe: serialized FMU state (fields in state_codec.h, frame in common/state_frame.h). */
#include "state_codec.h"
#include "state_frame.h"

#define N_DOUBLES (15 + 2 + 2 + N_STATES + 4 + 3 + 2)
#define N_INTS 6

static const StateFormat FORMAT = {"CPST", STATE_FORMAT_VERSION, 8 * N_DOUBLES + 4 * N_INTS};

size_t state_size(void)
{
    return state_frame_size(&FORMAT);
}

/* The fields, in serialized order. */
static void field_pointers(Model *M, double *d[N_DOUBLES], int *n[N_INTS])
{
    int i = 0, j;
    d[i++] = &M->m; d[i++] = &M->k; d[i++] = &M->c; d[i++] = &M->b; d[i++] = &M->gap;
    d[i++] = &M->torque; d[i++] = &M->F0; d[i++] = &M->f_exc; d[i++] = &M->amp_g;
    d[i++] = &M->f_start; d[i++] = &M->f_stop; d[i++] = &M->sweep_rate; d[i++] = &M->g_n;
    d[i++] = &M->F_c; d[i++] = &M->v_eps;
    d[i++] = &M->F_in; d[i++] = &M->a_base_in;
    d[i++] = &M->time; d[i++] = &M->start_time;
    for (j = 0; j < N_STATES; j++) d[i++] = &M->s[j];
    d[i++] = &M->amp_x; d[i++] = &M->amp_a; d[i++] = &M->amp_F; d[i++] = &M->phase_x;
    d[i++] = &M->rel_tol; d[i++] = &M->h_next; d[i++] = &M->x_scale;
    d[i++] = &M->drive_t0; d[i++] = &M->drive_cycles0;
    n[0] = &M->spring; n[1] = &M->excitation; n[2] = &M->mode; n[3] = &M->escaped;
    n[4] = (int *)&M->phase; n[5] = NULL; /* period is a long: handled separately */
}

void state_encode(const void *state, const char *token, unsigned char *buf)
{
    const Model *M = (const Model *)state;
    double *d[N_DOUBLES];
    int *n[N_INTS];
    unsigned char *p = state_frame_open(&FORMAT, token, buf);
    int i;
    field_pointers((Model *)M, d, n);
    for (i = 0; i < N_DOUBLES; i++, p += 8) state_put_f64(p, *d[i]);
    for (i = 0; i < N_INTS - 1; i++, p += 4) state_put_u32(p, (uint32_t)*n[i]);
    state_put_u32(p, (uint32_t)M->period);
    state_frame_seal(&FORMAT, buf);
}

Status state_decode(Model *M, const char *token, const unsigned char *buf, size_t size)
{
    double *d[N_DOUBLES];
    int *n[N_INTS];
    const unsigned char *fields = state_frame_check(M, &FORMAT, token, buf, size), *p;
    Model copy;
    int i;
    if (!fields) return STATUS_ERROR;
    copy = *M;
    field_pointers(&copy, d, n);
    p = fields;
    for (i = 0; i < N_DOUBLES; i++, p += 8) *d[i] = state_get_f64(p);
    for (i = 0; i < N_INTS - 1; i++, p += 4) *n[i] = (int)state_get_u32(p);
    copy.period = (long)state_get_u32(p);
    if (copy.spring < 1 || copy.spring > 3 || copy.excitation < 1 || copy.excitation > 4 ||
        !(copy.m > 0.0) || (int)copy.phase < PHASE_INSTANTIATED || (int)copy.phase > PHASE_ERROR) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "state: the decoded values are inconsistent");
        return STATUS_ERROR;
    }
    *M = copy;
    model_prepare(M);
    /* model_prepare re-derives the clearance mode from x; keep the stored one */
    M->mode = (int)state_get_u32(fields + 8 * N_DOUBLES + 8);
    return STATUS_OK;
}

/* ClampPipe: serialized FMU state (layout in state_codec.h). */
#include <string.h>
#include <stdint.h>
#include "state_codec.h"

#define TOKEN_BYTES 40
#define HEADER_BYTES (12 + TOKEN_BYTES)
#define N_DOUBLES (15 + 2 + 2 + N_STATES + 4 + 3 + 2)
#define N_INTS 6

static uint32_t crc32(const unsigned char *p, size_t n)
{
    uint32_t c = 0xFFFFFFFFu;
    size_t i;
    int k;
    for (i = 0; i < n; i++) {
        c ^= p[i];
        for (k = 0; k < 8; k++) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
    }
    return c ^ 0xFFFFFFFFu;
}

static void put_u32(unsigned char *p, uint32_t v)
{
    int i;
    for (i = 0; i < 4; i++) p[i] = (unsigned char)(v >> (8 * i));
}

static uint32_t get_u32(const unsigned char *p)
{
    uint32_t v = 0;
    int i;
    for (i = 0; i < 4; i++) v |= (uint32_t)p[i] << (8 * i);
    return v;
}

static void put_f64(unsigned char *p, double d)
{
    uint64_t u;
    int i;
    memcpy(&u, &d, sizeof(u));
    for (i = 0; i < 8; i++) p[i] = (unsigned char)(u >> (8 * i));
}

static double get_f64(const unsigned char *p)
{
    uint64_t u = 0;
    double d;
    int i;
    for (i = 0; i < 8; i++) u |= (uint64_t)p[i] << (8 * i);
    memcpy(&d, &u, sizeof(d));
    return d;
}

size_t state_size(void)
{
    return HEADER_BYTES + 8 * N_DOUBLES + 4 * N_INTS + 4;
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

void state_encode(const Model *M, const char *token, unsigned char *buf)
{
    double *d[N_DOUBLES];
    int *n[N_INTS];
    unsigned char *p = buf;
    size_t size = state_size(), len;
    int i;
    field_pointers((Model *)M, d, n);
    memcpy(p, "CPST", 4);
    put_u32(p + 4, STATE_FORMAT_VERSION);
    put_u32(p + 8, (uint32_t)size);
    memset(p + 12, 0, TOKEN_BYTES);
    len = strlen(token);
    memcpy(p + 12, token, len < TOKEN_BYTES ? len : TOKEN_BYTES);
    p += HEADER_BYTES;
    for (i = 0; i < N_DOUBLES; i++, p += 8) put_f64(p, *d[i]);
    for (i = 0; i < N_INTS - 1; i++, p += 4) put_u32(p, (uint32_t)*n[i]);
    put_u32(p, (uint32_t)M->period); p += 4;
    put_u32(p, crc32(buf, size - 4));
}

Status state_decode(Model *M, const char *token, const unsigned char *buf, size_t size)
{
    double *d[N_DOUBLES];
    int *n[N_INTS];
    char stored[TOKEN_BYTES + 1], expected[TOKEN_BYTES + 1];
    const unsigned char *p;
    Model copy;
    uint32_t version;
    int i;
    if (!buf || size < HEADER_BYTES + 4 || memcmp(buf, "CPST", 4) != 0) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "state: the bytes are not a serialized ClampPipe state");
        return STATUS_ERROR;
    }
    version = get_u32(buf + 4);
    if (version != STATE_FORMAT_VERSION) {
        model_log(M, STATUS_ERROR, LOG_ERROR,
                  "state: format version %u is not supported (this FMU reads version %u)",
                  (unsigned)version, STATE_FORMAT_VERSION);
        return STATUS_ERROR;
    }
    if (get_u32(buf + 8) != size || size != state_size()) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "state: %lu bytes given, %lu expected",
                  (unsigned long)size, (unsigned long)state_size());
        return STATUS_ERROR;
    }
    if (get_u32(buf + size - 4) != crc32(buf, size - 4)) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "state: checksum mismatch: the state is corrupted");
        return STATUS_ERROR;
    }
    memcpy(stored, buf + 12, TOKEN_BYTES); stored[TOKEN_BYTES] = '\0';
    memset(expected, 0, sizeof(expected));
    strncpy(expected, token, TOKEN_BYTES);
    if (strcmp(stored, expected) != 0) {
        model_log(M, STATUS_ERROR, LOG_ERROR,
                  "state: made by another model (token %s), this FMU is %s", stored, expected);
        return STATUS_ERROR;
    }
    copy = *M;
    field_pointers(&copy, d, n);
    p = buf + HEADER_BYTES;
    for (i = 0; i < N_DOUBLES; i++, p += 8) *d[i] = get_f64(p);
    for (i = 0; i < N_INTS - 1; i++, p += 4) *n[i] = (int)get_u32(p);
    copy.period = (long)get_u32(p);
    copy.phase = M->phase;            /* the life cycle is not part of the state */
    if (copy.spring < 1 || copy.spring > 3 || copy.excitation < 1 || copy.excitation > 4 ||
        !(copy.m > 0.0) || (int)copy.phase < PHASE_INSTANTIATED || (int)copy.phase > PHASE_ERROR) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "state: the decoded values are inconsistent");
        return STATUS_ERROR;
    }
    *M = copy;
    model_prepare(M);
    /* model_prepare re-derives the clearance mode from x; keep the stored one */
    p = buf + HEADER_BYTES + 8 * N_DOUBLES + 8;
    M->mode = (int)get_u32(p);
    return STATUS_OK;
}

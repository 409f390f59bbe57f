/* EngineCasing: serialized FMU state (layout in state_codec.h). */
#include <math.h>
#include <string.h>
#include <stdint.h>
#include "state_codec.h"

#define TOKEN_BYTES 40
#define HEADER_BYTES (12 + TOKEN_BYTES)
#define N_DOUBLES 14
#define N_INTS 2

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
static void field_pointers(Snapshot *S, double *d[N_DOUBLES], int *n[N_INTS])
{
    Parameters *p = &S->p;
    int i = 0;
    d[i++] = &p->f_shaft_start; d[i++] = &p->f_shaft_stop; d[i++] = &p->run_up_rate; d[i++] = &p->run_up_start;
    d[i++] = &p->amp_1x; d[i++] = &p->amp_2x; d[i++] = &p->f_ref; d[i++] = &p->amplitude_exponent;
    d[i++] = &p->phase_2x; d[i++] = &p->noise_rms; d[i++] = &p->noise_f_low; d[i++] = &p->noise_f_high;
    d[i++] = &S->time; d[i++] = &S->start_time;
    n[0] = &p->noise_components; n[1] = &p->seed;
}

void state_encode(const Snapshot *S, const char *token, unsigned char *buf)
{
    Snapshot copy = *S;
    double *d[N_DOUBLES];
    int *n[N_INTS];
    unsigned char *p = buf;
    size_t size = state_size(), len = strlen(token);
    int i;
    field_pointers(&copy, d, n);
    memcpy(p, "ECST", 4);
    put_u32(p + 4, STATE_FORMAT_VERSION);
    put_u32(p + 8, (uint32_t)size);
    memset(p + 12, 0, TOKEN_BYTES);
    memcpy(p + 12, token, len < TOKEN_BYTES ? len : TOKEN_BYTES);
    p += HEADER_BYTES;
    for (i = 0; i < N_DOUBLES; i++, p += 8) put_f64(p, *d[i]);
    for (i = 0; i < N_INTS; i++, p += 4) put_u32(p, (uint32_t)*n[i]);
    put_u32(p, crc32(buf, size - 4));
}

Status state_decode(const Model *M, const char *token, const unsigned char *buf, size_t size, Snapshot *S)
{
    double *d[N_DOUBLES];
    int *n[N_INTS];
    char stored[TOKEN_BYTES + 1], expected[TOKEN_BYTES + 1];
    const unsigned char *p;
    Snapshot copy;
    uint32_t version;
    int i;
    if (!buf || size < HEADER_BYTES + 4 || memcmp(buf, "ECST", 4) != 0) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "state: the bytes are not a serialized EngineCasing state");
        return STATUS_ERROR;
    }
    version = get_u32(buf + 4);
    if (version != STATE_FORMAT_VERSION) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "state: format version %u is not supported (this FMU reads version %u)",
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
        model_log(M, STATUS_ERROR, LOG_ERROR, "state: made by another model (token %s), this FMU is %s",
                  stored, expected);
        return STATUS_ERROR;
    }
    memset(&copy, 0, sizeof(copy));
    field_pointers(&copy, d, n);
    p = buf + HEADER_BYTES;
    for (i = 0; i < N_DOUBLES; i++, p += 8) *d[i] = get_f64(p);
    for (i = 0; i < N_INTS; i++, p += 4) *n[i] = (int)get_u32(p);
    if (!isfinite(copy.time) || !isfinite(copy.start_time) || model_check(M, &copy.p) != STATUS_OK) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "state: the decoded values are inconsistent");
        return STATUS_ERROR;
    }
    *S = copy;
    return STATUS_OK;
}

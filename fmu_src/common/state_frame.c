/* The frame of a serialized FMU state (layout in state_frame.h). */
#include <string.h>
#include "state_frame.h"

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

void state_put_u32(unsigned char *p, uint32_t v)
{
    int i;
    for (i = 0; i < 4; i++) p[i] = (unsigned char)(v >> (8 * i));
}

uint32_t state_get_u32(const unsigned char *p)
{
    uint32_t v = 0;
    int i;
    for (i = 0; i < 4; i++) v |= (uint32_t)p[i] << (8 * i);
    return v;
}

void state_put_f64(unsigned char *p, double d)
{
    uint64_t u;
    int i;
    memcpy(&u, &d, sizeof(u));
    for (i = 0; i < 8; i++) p[i] = (unsigned char)(u >> (8 * i));
}

double state_get_f64(const unsigned char *p)
{
    uint64_t u = 0;
    double d;
    int i;
    for (i = 0; i < 8; i++) u |= (uint64_t)p[i] << (8 * i);
    memcpy(&d, &u, sizeof(d));
    return d;
}

size_t state_frame_size(const StateFormat *f)
{
    return STATE_HEADER_BYTES + f->fields + 4;
}

unsigned char *state_frame_open(const StateFormat *f, const char *token, unsigned char *buf)
{
    size_t len = strlen(token);
    memcpy(buf, f->magic, 4);
    state_put_u32(buf + 4, f->version);
    state_put_u32(buf + 8, (uint32_t)state_frame_size(f));
    memset(buf + 12, 0, STATE_TOKEN_BYTES);
    memcpy(buf + 12, token, len < STATE_TOKEN_BYTES ? len : STATE_TOKEN_BYTES);
    return buf + STATE_HEADER_BYTES;
}

void state_frame_seal(const StateFormat *f, unsigned char *buf)
{
    size_t size = state_frame_size(f);
    state_put_u32(buf + size - 4, crc32(buf, size - 4));
}

const unsigned char *state_frame_check(const Model *M, const StateFormat *f, const char *token,
                                       const unsigned char *buf, size_t size)
{
    char stored[STATE_TOKEN_BYTES + 1], expected[STATE_TOKEN_BYTES + 1];
    size_t want = state_frame_size(f);
    uint32_t version;
    if (!buf || size < STATE_HEADER_BYTES + 4 || memcmp(buf, f->magic, 4) != 0) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "state: the bytes are not a serialized %s state",
                  MODEL_IDENTIFIER_STRING);
        return NULL;
    }
    version = state_get_u32(buf + 4);
    if (version != f->version) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "state: format version %u is not supported (this FMU reads version %u)",
                  (unsigned)version, (unsigned)f->version);
        return NULL;
    }
    if (state_get_u32(buf + 8) != size || size != want) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "state: %lu bytes given, %lu expected",
                  (unsigned long)size, (unsigned long)want);
        return NULL;
    }
    if (state_get_u32(buf + size - 4) != crc32(buf, size - 4)) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "state: checksum mismatch: the state is corrupted");
        return NULL;
    }
    memcpy(stored, buf + 12, STATE_TOKEN_BYTES); stored[STATE_TOKEN_BYTES] = '\0';
    memset(expected, 0, sizeof(expected));
    strncpy(expected, token, STATE_TOKEN_BYTES);
    if (strcmp(stored, expected) != 0) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "state: made by another model (token %s), this FMU is %s",
                  stored, expected);
        return NULL;
    }
    return buf + STATE_HEADER_BYTES;
}

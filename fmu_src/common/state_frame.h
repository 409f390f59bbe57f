/*
 * The frame around every model's serialized FMU state; the model's codec (state_codec.c) writes
 * and reads only its own fields, between the header and the checksum.
 *
 * Layout (all integers little-endian, doubles as IEEE 754 binary64 little-endian):
 *   bytes 0-3    magic, four characters naming the model's format (e.g. "CPST")
 *   bytes 4-7    format version (uint32) of the model's fields
 *   bytes 8-11   total size in bytes (uint32), including the checksum
 *   bytes 12-51  instantiation token, NUL padded (40 bytes)
 *   bytes 52-    the model's fields
 *   last 4       CRC-32 (IEEE 802.3) of everything before it
 */
#ifndef FMU_STATE_FRAME_H
#define FMU_STATE_FRAME_H

#include <stddef.h>
#include <stdint.h>
#include "model.h"

#define STATE_TOKEN_BYTES 40
#define STATE_HEADER_BYTES (12 + STATE_TOKEN_BYTES)

/* What a model's serialized state looks like from outside. */
typedef struct {
    const char *magic;    /* four characters */
    uint32_t version;     /* format version of the fields */
    size_t fields;        /* bytes of the model's fields */
} StateFormat;

/* Total size: header, fields and checksum. */
size_t state_frame_size(const StateFormat *f);
/* Write the header into buf (state_frame_size bytes); returns where the fields go. */
unsigned char *state_frame_open(const StateFormat *f, const char *token, unsigned char *buf);
/* Write the checksum, once the fields are in. */
void state_frame_seal(const StateFormat *f, unsigned char *buf);
/* Check magic, version, size, checksum and token, in that order; returns the fields, or NULL
   after logging through M what is wrong. */
const unsigned char *state_frame_check(const Model *M, const StateFormat *f, const char *token,
                                       const unsigned char *buf, size_t size);

/* Little-endian fields */
void state_put_u32(unsigned char *p, uint32_t v);
uint32_t state_get_u32(const unsigned char *p);
void state_put_f64(unsigned char *p, double d);
double state_get_f64(const unsigned char *p);

#endif

/*
 * EngineCasing: the FMU state and its serialized form.
 *
 * Layout (all integers little-endian, doubles as IEEE 754 binary64 little-endian):
 *   bytes 0-3    magic "ECST"
 *   bytes 4-7    format version (uint32), STATE_FORMAT_VERSION
 *   bytes 8-11   total size in bytes (uint32), including the checksum
 *   bytes 12-51  instantiation token, NUL padded (40 bytes)
 *   bytes 52-     the 12 Float64 parameters in value-reference order, time, start_time,
 *                then noise_components and seed (uint32)
 *   last 4       CRC-32 (IEEE 802.3) of everything before it
 * No pointers are stored; the multisine table is recomputed from the parameters on restore.
 */
#ifndef ENGINECASING_STATE_CODEC_H
#define ENGINECASING_STATE_CODEC_H

#include <stddef.h>
#include "model.h"

#define STATE_FORMAT_VERSION 1u

/* What an FMU state holds. */
typedef struct {
    Parameters p;
    double time, start_time;
} Snapshot;

size_t state_size(void);
/* Write the snapshot into buf (state_size() bytes). */
void state_encode(const Snapshot *S, const char *token, unsigned char *buf);
/* Read buf into *S; on failure *S is unchanged and a message is logged through M. */
Status state_decode(const Model *M, const char *token, const unsigned char *buf, size_t size, Snapshot *S);

#endif

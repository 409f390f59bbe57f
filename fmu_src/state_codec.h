/*
 * ClampPipe: serialized FMU state.
 *
 * Layout (all integers little-endian, doubles as IEEE 754 binary64 little-endian):
 *   bytes 0-3    magic "CPST"
 *   bytes 4-7    format version (uint32), STATE_FORMAT_VERSION
 *   bytes 8-11   total size in bytes (uint32), including the checksum
 *   bytes 12-51  instantiation token, NUL padded (40 bytes)
 *   ...          the fields below, in this order
 *   last 4       CRC-32 (IEEE 802.3) of everything before it
 * No pointers are stored; derived quantities (the clamp) are recomputed on restore.
 */
#ifndef CLAMPPIPE_STATE_CODEC_H
#define CLAMPPIPE_STATE_CODEC_H

#include <stddef.h>
#include "model.h"

#define STATE_FORMAT_VERSION 1u

size_t state_size(void);
/* Write the state of M into buf (state_size() bytes). */
void state_encode(const Model *M, const char *token, unsigned char *buf);
/* Restore M from buf; on failure nothing is changed and a message is logged. */
Status state_decode(Model *M, const char *token, const unsigned char *buf, size_t size);

#endif

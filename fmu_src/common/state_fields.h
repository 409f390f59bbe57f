/*
 * A model's serialized fields as one table: each entry a type and an offset into the model's
 * snapshot (a Model, or a struct of the model's own), in serialized order. The walkers below
 * write and read the fields between state_frame.h's header and checksum, so a model's codec
 * (state_codec.c) lists its fields once and writes no loop of its own.
 *
 * Widths: FIELD_F64 8 bytes (IEEE 754 binary64), FIELD_INT, FIELD_PHASE and FIELD_LONG 4 bytes
 * (uint32), all little-endian (state_frame.h). FIELD_PHASE is a LifePhase member.
 */
#ifndef FMU_STATE_FIELDS_H
#define FMU_STATE_FIELDS_H

#include <stddef.h>

typedef enum { FIELD_F64, FIELD_INT, FIELD_PHASE, FIELD_LONG } FieldType;

typedef struct {
    FieldType type;
    size_t offset;     /* bytes from the start of the snapshot */
} StateField;

/* Bytes the n fields take serialized. */
size_t state_fields_bytes(const StateField *fields, size_t n);

/* The n fields of the snapshot at base into p (state_fields_bytes bytes). */
void state_fields_put(const StateField *fields, size_t n, const void *base, unsigned char *p);

/* The n fields from p into the snapshot at base (what the table does not list is left as it is). */
void state_fields_get(const StateField *fields, size_t n, const unsigned char *p, void *base);

/* The index of the first FIELD_F64 of the snapshot at base that is NaN or infinite; n if none. */
size_t state_fields_nonfinite(const StateField *fields, size_t n, const void *base);

#endif

/* The walkers over a model's table of serialized fields (see state_fields.h). */
#include <math.h>
#include <stdint.h>
#include "state_fields.h"
#include "state_frame.h"
#include "fmu_common.h"

static size_t field_bytes(FieldType type)
{
    return type == FIELD_F64 ? 8 : 4;
}

size_t state_fields_bytes(const StateField *fields, size_t n)
{
    size_t i, bytes = 0;
    for (i = 0; i < n; i++) bytes += field_bytes(fields[i].type);
    return bytes;
}

void state_fields_put(const StateField *fields, size_t n, const void *base, unsigned char *p)
{
    size_t i;
    for (i = 0; i < n; i++) {
        const void *at = (const unsigned char *)base + fields[i].offset;
        switch (fields[i].type) {
        case FIELD_F64: state_put_f64(p, *(const double *)at); break;
        case FIELD_INT: state_put_u32(p, (uint32_t)*(const int *)at); break;
        case FIELD_PHASE: state_put_u32(p, (uint32_t)*(const LifePhase *)at); break;
        case FIELD_LONG: state_put_u32(p, (uint32_t)*(const long *)at); break;
        }
        p += field_bytes(fields[i].type);
    }
}

void state_fields_get(const StateField *fields, size_t n, const unsigned char *p, void *base)
{
    size_t i;
    for (i = 0; i < n; i++) {
        void *at = (unsigned char *)base + fields[i].offset;
        switch (fields[i].type) {
        case FIELD_F64: *(double *)at = state_get_f64(p); break;
        case FIELD_INT: *(int *)at = (int)state_get_u32(p); break;
        case FIELD_PHASE: *(LifePhase *)at = (LifePhase)state_get_u32(p); break;
        case FIELD_LONG: *(long *)at = (long)state_get_u32(p); break;
        }
        p += field_bytes(fields[i].type);
    }
}

size_t state_fields_nonfinite(const StateField *fields, size_t n, const void *base)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (fields[i].type == FIELD_F64 && !isfinite(*(const double *)((const unsigned char *)base + fields[i].offset)))
            return i;
    return n;
}

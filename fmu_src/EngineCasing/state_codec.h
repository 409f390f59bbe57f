/*
 * EngineCasing: the FMU state and its serialized form, inside the frame of common/state_frame.h
 * (magic "ECST", format version, size, instantiation token, ..., CRC-32). The fields, in this
 * order: the 12 Float64 parameters in value-reference order, time, start_time (binary64), then
 * noise_components, seed and the life-cycle phase the state was taken in (uint32).
 * No pointers are stored; the multisine table is recomputed from the parameters on restore.
 */
#ifndef ENGINECASING_STATE_CODEC_H
#define ENGINECASING_STATE_CODEC_H

#include <stddef.h>
#include "model.h"

#define STATE_FORMAT_VERSION 2u

/* What an FMU state holds. */
typedef struct {
    Parameters p;
    double time, start_time;
    int phase;      /* LifePhase: a restored state brings the phase it was taken in */
} Snapshot;

/* A snapshot is a Snapshot; state_size, state_capture, state_apply, state_encode and state_decode
   are declared in common/model_interface.h. */
#include "model_interface.h"

#endif

/*
 * ClampPipe: serialized FMU state, inside the frame of common/state_frame.h (magic "CPST",
 * format version, size, instantiation token, ..., CRC-32). The fields, in this order:
 *   the 15 Float64 parameters, F_in, a_base_in, time, start_time, the N_STATES states,
 *   amp_x, amp_a, amp_F, phase_x, rel_tol, h_next, x_scale, drive_t0, drive_cycles0 (binary64),
 *   then spring, excitation, mode, escaped, phase and period (uint32); one table in state_codec.c.
 * phase is the life-cycle phase the state was taken in: a restored state brings it.
 * No pointers are stored; derived quantities (the clamp) are recomputed on restore.
 */
#ifndef CLAMPPIPE_STATE_CODEC_H
#define CLAMPPIPE_STATE_CODEC_H

#include <stddef.h>
#include "model.h"

#define STATE_FORMAT_VERSION 1u

/* A snapshot is a whole Model; state_size, state_capture, state_apply, state_encode and
   state_decode are declared in common/model_interface.h. */
#include "model_interface.h"

#endif

/*
 * ClampPipe: the Co-Simulation integrator.
 *
 * Dormand-Prince 5(4) with step-size control and its fourth-order dense output, which
 * locates the clearance kinks (the same event indicators as Model Exchange) so that no
 * step straddles one; steps also end exactly on every drive-period boundary, where the
 * period's fundamental is latched.
 */
#ifndef CLAMPPIPE_INTEGRATOR_H
#define CLAMPPIPE_INTEGRATOR_H

#include "model.h"

/* Advance M from M->time to t_end. Returns OK, DISCARD (escape: M->time is the last
   successful time) or ERROR (with a log message). */
Status integrator_advance(Model *M, double t_end);

#endif

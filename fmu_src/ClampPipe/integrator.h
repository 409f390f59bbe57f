/*
 * ClampPipe: the Co-Simulation integrator.
 *
 * Dormand-Prince 8(5,3) (DOP853) with step-size control. Steps end exactly on every
 * drive-period boundary (where the period's fundamental is latched) and on every
 * clearance kink: a kink is found from the Hermite interpolant of the step that crossed it
 * and then landed on by secant iteration with real steps, so no step straddles one.
 */
#ifndef CLAMPPIPE_INTEGRATOR_H
#define CLAMPPIPE_INTEGRATOR_H

#include "model.h"

/* What one integrator_advance did: accepted steps (those that end on a kink among them), trial
   steps rejected by the error control, and clearance kinks landed on. */
typedef struct {
    long steps, rejected, kinks;
} IntegratorCounts;

/* Advance M from M->core.time to t_end; *counts receives what it took. Returns OK, DISCARD
   (escape: M->core.time is the last successful time) or ERROR (with a log message). */
Status integrator_advance(Model *M, double t_end, IntegratorCounts *counts);

#endif

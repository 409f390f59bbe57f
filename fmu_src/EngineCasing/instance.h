/*
 * EngineCasing: what both FMI layers do the same way, on a Model.
 * The layers translate types and status codes; the logic lives here once.
 */
#ifndef ENGINECASING_INSTANCE_H
#define ENGINECASING_INSTANCE_H

#include <stddef.h>
#include "model.h"

/* Enter/exit initialization. Exit prepares the model (checks, multisine table) and moves to
   next_phase, or to the error phase when a parameter is inconsistent. */
void instance_enter_initialization(Model *M, double start_time);
Status instance_exit_initialization(Model *M, LifePhase next_phase);

/* Co-Simulation step from current_time over step; *last_time receives the last time reached. */
Status instance_do_step(Model *M, double current_time, double step, double *last_time);

/* Model Exchange */
Status instance_set_time(Model *M, double t);
Status instance_check_states(Model *M, const char *fn, size_t n);   /* n must be 0 */

/* FMU state: a pointer-free copy of the parameters and time (get/set/free), and its serialized
   form (state_codec.h). */
Status instance_get_state(Model *M, void **state);
Status instance_set_state(Model *M, const void *state);
void instance_free_state(Model *M, void **state);
size_t instance_state_size(void);
Status instance_serialize(Model *M, const void *state, unsigned char *bytes, size_t size);
Status instance_deserialize(Model *M, const unsigned char *bytes, size_t size, void **state);

/* Back to the instantiated state with default values; logging and memory are kept. */
void instance_reset(Model *M);

/* Log categories: enable/disable the named ones (all when n == 0); Error on an unknown name. */
Status instance_set_logging(Model *M, int on, size_t n, const char *const categories[]);

#endif

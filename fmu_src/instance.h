/*
 * ClampPipe: what both FMI layers do the same way, on a Model.
 * The layers translate types and status codes; the logic lives here once.
 */
#ifndef CLAMPPIPE_INSTANCE_H
#define CLAMPPIPE_INSTANCE_H

#include <stddef.h>
#include "model.h"

/* Enter/exit initialization: states start at rest at start_time. */
void instance_enter_initialization(Model *M, double start_time, int tolerance_defined, double tolerance);
Status instance_exit_initialization(Model *M);

/* Co-Simulation step from current_time over step; *last_time receives the last time reached. */
Status instance_do_step(Model *M, double current_time, double step, double *last_time);

/* Model Exchange: handle the events due at M->time. */
void instance_update_discrete(Model *M, int *states_changed, int *next_defined, double *next_time);
Status instance_set_time(Model *M, double t);
Status instance_set_states(Model *M, const double *x, size_t n);
Status instance_completed_step(Model *M, int *terminate);

/* Derivatives: dv_unknown = J dv_known, and sensitivity = J^T seed. */
Status instance_directional(Model *M, const unsigned *unknowns, size_t n_unknowns,
                            const unsigned *knowns, size_t n_knowns,
                            const double *seed, double *out);
Status instance_adjoint(Model *M, const unsigned *unknowns, size_t n_unknowns,
                        const unsigned *knowns, size_t n_knowns,
                        const double *seed, double *out);

/* FMU state: a copy of the model (get/set/free), and its serialized form (state_codec.h). */
Status instance_get_state(Model *M, void **state);
Status instance_set_state(Model *M, const void *state);
void instance_free_state(void **state);
size_t instance_state_size(void);
Status instance_serialize(Model *M, const void *state, unsigned char *bytes, size_t size);
Status instance_deserialize(Model *M, const unsigned char *bytes, size_t size, void **state);

/* Back to the instantiated state with default values; logging is kept. */
void instance_reset(Model *M);

/* Log categories: enable/disable the named ones (all when n == 0). Returns 0 on an unknown name. */
Status instance_set_logging(Model *M, int on, size_t n, const char *const categories[]);

#endif

/* The directional and adjoint derivatives of every model that provides them (config.h's
   PROVIDES_DIRECTIONAL_DERIVATIVE, PROVIDES_ADJOINT_DERIVATIVE): J seed and J^T seed, summed from
   the model's partial derivatives (model_partial, model_interface.h). */
#include "model_interface.h"

#if PROVIDES_DIRECTIONAL_DERIVATIVE
Status instance_directional(Model *M, const unsigned *unknowns, size_t n_unknowns,
                            const unsigned *knowns, size_t n_knowns,
                            const double *seed, double *out)
{
    size_t i, j;
    double p;
    for (i = 0; i < n_unknowns; i++) {
        out[i] = 0.0;
        for (j = 0; j < n_knowns; j++) {
            if (model_partial(M, unknowns[i], knowns[j], &p) != STATUS_OK) return STATUS_ERROR;
            out[i] += p * seed[j];
        }
    }
    return STATUS_OK;
}
#endif

#if PROVIDES_ADJOINT_DERIVATIVE
Status instance_adjoint(Model *M, const unsigned *unknowns, size_t n_unknowns,
                        const unsigned *knowns, size_t n_knowns,
                        const double *seed, double *out)
{
    size_t i, j;
    double p;
    for (j = 0; j < n_knowns; j++) {
        out[j] = 0.0;
        for (i = 0; i < n_unknowns; i++) {
            if (model_partial(M, unknowns[i], knowns[j], &p) != STATUS_OK) return STATUS_ERROR;
            out[j] += p * seed[i];
        }
    }
    return STATUS_OK;
}
#endif

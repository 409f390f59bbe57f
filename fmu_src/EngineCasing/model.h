/*
 * EngineCasing: the engine-casing vibration source, independent of any FMI version.
 *
 * A pure function of time t (s): a shaft that holds f_shaft_start, ramps linearly at
 * run_up_rate from run_up_start to f_shaft_stop and holds it, and the casing acceleration
 *
 *     a_casing = a_1x + a_2x + a_noise
 *     a_1x     = amp_1x (f / f_ref)^amplitude_exponent cos(theta)
 *     a_2x     = amp_2x (f / f_ref)^amplitude_exponent cos(2 theta + phase_2x)
 *     a_noise  = noise_rms sqrt(2 / N) sum_j cos(2 pi f_j t + phi_j)       (random-phase multisine)
 *
 * with theta = 2 pi integral_0^t f dt in closed form. The multisine frequencies
 * f_j = noise_f_low + (j + u_j) df and phases phi_j = 2 pi p_j come from splitmix64 seeded
 * with `seed` (draws u_0, p_0, u_1, p_1, ...); they are computed once when initialization
 * ends. Python mirror: classifier/cosim/casing.py.
 */
#ifndef ENGINECASING_MODEL_H
#define ENGINECASING_MODEL_H

#include <stddef.h>
#include <stdint.h>
#include "config.h"
#include "fmu_common.h"   /* Status, LogCategory, LifePhase, LogSink, AllocFn, FreeFn (common/) */

/* The parameters: everything the FMU state has to carry besides time. */
typedef struct {
    double f_shaft_start, f_shaft_stop, run_up_rate, run_up_start;           /* Hz, Hz, Hz/s, s */
    double amp_1x, amp_2x, f_ref, amplitude_exponent, phase_2x;              /* m/s2, m/s2, Hz, -, rad */
    double noise_rms, noise_f_low, noise_f_high;                             /* m/s2, Hz, Hz */
    int noise_components, seed;
} Parameters;

/* The outputs at one time. */
typedef struct {
    double a_casing, a_1x, a_2x, a_noise;   /* m/s2 */
    double f_shaft;                         /* Hz */
    double theta_shaft;                     /* rad, unwrapped, theta(0) = 0 */
} Outputs;

typedef struct {
    Parameters p;
    FmuCore core;            /* time, start time, phase, logging: what the shared code uses */
    /* derived by model_prepare (valid while prepared != 0) */
    int prepared;
    double sweep_sign;       /* +1 run-up, -1 run-down, 0 constant */
    double ramp_duration;    /* s, |f_stop - f_start| / rate */
    double ramp_cycles;      /* shaft revolutions during the ramp */
    double noise_gain;       /* m/s2, noise_rms sqrt(2 / N), 0 without noise */
    /* the multisine: noise_f[j] (Hz) and noise_p[j] (phase / 2 pi), one allocation */
    double *noise_f, *noise_p;
    int noise_n, noise_capacity;
    /* outputs cached at cache_time (valid while cache_ok != 0) */
    int cache_ok;
    double cache_time;
    Outputs cache;
} Model;

/* Life cycle */
void model_defaults(Model *M);                  /* parameters to their defaults (memory kept) */
Status model_check(const Model *M, const Parameters *p);   /* every range and noise_f_low < noise_f_high */
Status model_prepare(Model *M);                 /* check, derive, compute the multisine table */
void model_release(Model *M);                   /* free the multisine table */

/* Equations */
uint64_t model_splitmix64(uint64_t *state);
double model_uniform(uint64_t *state);          /* (z >> 11) 2^-53 in [0, 1) */
double model_shaft_frequency(const Model *M, double t);
double model_shaft_cycles(const Model *M, double t);   /* theta / 2 pi */
double model_noise(const Model *M, double t);
void model_outputs(const Model *M, double t, Outputs *o);

/* The one accessor: every variable by value reference (prepares the model when needed). */
Status model_get_real(Model *M, unsigned vr, double *value);
Status model_set_real(Model *M, unsigned vr, double value);
Status model_get_int(Model *M, unsigned vr, int *value);
Status model_set_int(Model *M, unsigned vr, int value);

/* Logging (fmu_vlog on the members above) */
void model_log(const Model *M, Status status, unsigned category, const char *fmt, ...);

#endif

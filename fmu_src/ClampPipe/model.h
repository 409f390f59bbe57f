/*
 * ClampPipe: the clamp-pipe model, independent of any FMI version.
 *
 * A single-degree-of-freedom pipe mass on a clamp support (Lin et al. 2021, Eq. 6):
 *
 *     m x'' + c x' + f_s(x) + f_f(x') = F_ext(t) - m a_b(t)
 *
 * x is the displacement of the pipe relative to the base (m). f_s is the spring: cubic
 * k x + b x^3 (Eq. 5), clearance (Eq. 4) or the calibrated clamp law. f_f is a regularised
 * Coulomb friction F_c tanh(v / v_eps). The absolute acceleration of the pipe is
 * a_abs = x'' + a_b = (F_ext - c v - f_s - f_f) / m.
 *
 * The state vector has eight entries: x, v and six quadratures over the current drive
 * period, Q = integral of y * (cos theta, sin theta) dtheta for y = x, a_abs, F_support,
 * from which the amplitudes of the fundamental over the last complete drive period are
 * formed (internal excitations only). At every period boundary the quadratures are
 * latched into the amplitude outputs and reset to zero (a time event).
 */
#ifndef CLAMPPIPE_MODEL_H
#define CLAMPPIPE_MODEL_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include "config.h"
#include "fmu_common.h"   /* Status, LogCategory, LifePhase, LogSink (common/) */

/* The parameters of the clamp as the equations use them (after the spring law). */
typedef struct {
    double k;       /* N/m     linear support stiffness */
    double c;       /* N s/m   viscous damping */
    double b;       /* N/m^3   cubic coefficient (> 0 hardening, < 0 softening) */
    double F_c;     /* N       Coulomb friction force */
    double v_eps;   /* m/s     friction regularisation velocity */
    double gap;     /* m       full clearance: the dead zone of spring 2; the law's clearance for spring 3 */
    double x_escape;/* m       |x| beyond which a softening cubic has no restoring force (0: none) */
} Clamp;

typedef struct {
    /* parameters (value references in config.h) */
    double m, k, c, b, gap, torque, F0, f_exc, amp_g, f_start, f_stop, sweep_rate, g_n, F_c, v_eps;
    int spring, excitation;
    /* inputs */
    double F_in, a_base_in;
    /* the members the shared code uses (time, start time, phase, logging): common/fmu_common.h */
    FmuCore core;
    /* continuous states */
    double s[N_STATES];
    /* discrete state: which piece of the clearance spring is active (-1, 0, +1) */
    int mode;
    /* drive bookkeeping: the drive restarts from (drive_t0, drive_cycles0) whenever a tunable
       drive parameter is changed during the run, so its phase stays continuous */
    double drive_t0;            /* s, origin of the current drive segment */
    double drive_cycles0;       /* drive cycles completed at drive_t0 */
    long period;                /* number of completed drive periods */
    double amp_x, amp_a, amp_F, phase_x; /* latched from the last complete period */
    /* derived */
    Clamp clamp;
    double sweep_rate_signed;   /* Hz/s, negative for a down-sweep */
    double sweep_duration;      /* s, time to go from f_start to f_stop */
    double sweep_cycles;        /* drive cycles completed during the sweep */
    double inv_m;               /* 1/kg    1 / m */
    double two_over_v_eps;      /* s/m     2 / v_eps of the clamp: the friction's exp argument by a multiplication */
    double two_F_c_over_m;      /* m/s^2   2 F_c / m of the clamp */
    int escaped;                /* 1 once a softening response has left the potential well */
    double rel_tol;             /* Co-Simulation integrator tolerance */
    double h_next;              /* Co-Simulation integrator: next trial step (s), 0 = choose */
    double x_scale;             /* Co-Simulation integrator: largest |x| so far (m), the absolute error scale */
} Model;

/* States by index */
enum { S_X = 0, S_V = 1, S_QXC = 2, S_QXS = 3, S_QAC = 4, S_QAS = 5, S_QFC = 6, S_QFS = 7 };

/* Life cycle */
void model_defaults(Model *M);
Status model_prepare(Model *M);                 /* check parameters, evaluate the spring law */
void model_reset_states(Model *M, double start_time);

/* The one accessor: every variable by value reference. Integers are enumerations. */
Status model_get_real(Model *M, unsigned vr, double *value);
Status model_set_real(Model *M, unsigned vr, double value);
Status model_get_int(Model *M, unsigned vr, int *value);
Status model_set_int(Model *M, unsigned vr, int value);
int model_is_integer(unsigned vr);
Status model_get_bool(Model *M, unsigned vr, int *value);
Status model_set_bool(Model *M, unsigned vr, int value);

/* Everything the right-hand side computes at one point. */
typedef struct {
    double f_spring;  /* N     spring force */
    double f_friction;/* N     friction force */
    double F_ext;     /* N     external force on the pipe */
    double a_base;    /* m/s^2 base acceleration */
    double a_abs;     /* m/s^2 absolute acceleration of the pipe */
    double F_support; /* N     force through the clamp: c v + f_spring + f_friction */
    double theta;     /* rad   drive phase (internal excitations) */
    double cos_theta, sin_theta;
    double omega;     /* rad/s drive angular frequency, 0 without an internal drive */
} Point;

/* 1 + exp(u), the friction's denominator, inline: a call to libm's exp would make the compiler
   spill every live register around it, twelve times a step, and the exp is on the critical path
   from one stage to the next. exp(u) = 2^(n/32) (1 + q(r)) with 2^(j/32) from a table and
   q(r) = exp(r) - 1 by Taylor to degree 6 on |r| <= ln 2 / 64 (truncation below 4e-18), the
   1 added to 2^(n/32) before q's term (one addition less after the polynomial): within about
   1 ulp of 1 + exp(u). The argument is held to |u| <= 708, where exp stays finite and normal;
   beyond, 1 / (1 + exp(u)) is 0 or 1 to double precision anyway. */
static inline double model_one_plus_exp(double u)
{
    static const double T[32] = {   /* 2^(j/32), rounded to nearest */
        0x1.0000000000000p+0, 0x1.059b0d3158574p+0, 0x1.0b5586cf9890fp+0, 0x1.11301d0125b51p+0,
        0x1.172b83c7d517bp+0, 0x1.1d4873168b9aap+0, 0x1.2387a6e756238p+0, 0x1.29e9df51fdee1p+0,
        0x1.306fe0a31b715p+0, 0x1.371a7373aa9cbp+0, 0x1.3dea64c123422p+0, 0x1.44e086061892dp+0,
        0x1.4bfdad5362a27p+0, 0x1.5342b569d4f82p+0, 0x1.5ab07dd485429p+0, 0x1.6247eb03a5585p+0,
        0x1.6a09e667f3bcdp+0, 0x1.71f75e8ec5f74p+0, 0x1.7a11473eb0187p+0, 0x1.82589994cce13p+0,
        0x1.8ace5422aa0dbp+0, 0x1.93737b0cdc5e5p+0, 0x1.9c49182a3f090p+0, 0x1.a5503b23e255dp+0,
        0x1.ae89f995ad3adp+0, 0x1.b7f76f2fb5e47p+0, 0x1.c199bdd85529cp+0, 0x1.cb720dcef9069p+0,
        0x1.d5818dcfba487p+0, 0x1.dfc97337b9b5fp+0, 0x1.ea4afa2a490dap+0, 0x1.f50765b6e4540p+0,
    };
    const double shift = 0x1.8p52;                 /* adding it rounds to an integer */
    const double inv_ln2_32 = 0x1.71547652b82fep+5; /* 32 / ln 2 */
    const double ln2_32_hi = 0x1.62e42fef00000p-6;  /* ln 2 / 32, 32 bits: kd * hi is exact */
    const double ln2_32_lo = 0x1.473de6af278edp-39;
    double kd, r, r2, q, s;
    uint64_t ki, bits;
    if (u > 708.0) u = 708.0;
    else if (u < -708.0) u = -708.0;
    kd = u * inv_ln2_32 + shift;                   /* n = round(32 u / ln 2) in the low bits */
    memcpy(&ki, &kd, sizeof(ki));
    kd -= shift;
    r = (u - kd * ln2_32_hi) - kd * ln2_32_lo;     /* u = n ln 2 / 32 + r */
    /* s = 2^(n/32) = 2^(j/32) 2^k for n = 32 k + j: add k to the exponent of T[j] (the bits of
       the shift vanish in the 64-bit shift) */
    memcpy(&bits, &T[ki & 31], sizeof(bits));
    bits += (ki - (ki & 31)) << 47;
    memcpy(&s, &bits, sizeof(s));
    r2 = r * r;
    q = r + r2 * (0.5 + r * (1.0 / 6)) + (r2 * r2) * ((1.0 / 24) + r * (1.0 / 120) + r2 * (1.0 / 720));
    return (1.0 + s) + s * q;
}

/* The forces at one point, given the drive's (cos, sin): inline, because the Co-Simulation
   integrator evaluates them twelve times a step and the friction's exp and division are the
   critical path from one stage to the next. The friction F_c tanh(v / v_eps) is written as
   F_c - 2 F_c / (1 + exp(2 v / v_eps)) (tanh through one exp: the absolute error stays below
   1e-15 F_c), and the acceleration is arranged so that the division is the last operation but
   one before dv: r = (2 F_c / m) / (1 + exp(2 v / v_eps)). */
typedef struct {
    double f_spring, f_friction, F_ext, a_base, a_abs, F_support;
    double dv;        /* m/s^2 v' = a_abs - a_base */
} Forces;

static inline double model_spring_force(const Model *M, double x, int mode)
{
    const Clamp *C = &M->clamp;
    double d;
    if (M->spring != SPRING_CLEARANCE) return C->k * x + C->b * x * x * x;
    d = 0.5 * C->gap;
    if (mode > 0) return C->k * (x - d);
    if (mode < 0) return C->k * (x + d);
    return 0.0;
}

/* u is the friction's exp argument 2 v / v_eps, v * M->two_over_v_eps, as the caller has it (the
   integrator forms it from its stage sums alongside v, one multiplication earlier). */
static inline void model_forces(const Model *M, double x, double v, double u, int mode, double cos_theta,
                                double sin_theta, Forces *f)
{
    const Clamp *C = &M->clamp;
    double rest, r = 0.0;
    f->F_ext = 0.0;
    f->a_base = 0.0;
    switch (M->excitation) {
    case EXCITATION_FORCE_INPUT: f->F_ext = M->F_in; break;
    case EXCITATION_BASE_INPUT: f->a_base = M->a_base_in; break;
    case EXCITATION_HARMONIC_FORCE: f->F_ext = M->F0 * cos_theta; break;
    case EXCITATION_BASE_SWEEP: f->a_base = M->amp_g * M->g_n * sin_theta; break;
    default: break;
    }
    f->f_spring = model_spring_force(M, x, mode);
    /* everything but the friction's exp part, off the critical path */
    rest = (f->F_ext - C->c * v - f->f_spring - C->F_c) * M->inv_m;
    if (C->F_c > 0.0) r = M->two_F_c_over_m / model_one_plus_exp(u);
    f->a_abs = rest + r;
    f->dv = (rest - f->a_base) + r;
    f->f_friction = C->F_c - M->m * r;
    f->F_support = C->c * v + f->f_spring + f->f_friction;
}

/* Drive frequency (Hz) at time t: constant for the harmonic force, linear for the sweep
   (holding f_stop once reached), 0 without an internal drive. */
static inline double model_drive_frequency(const Model *M, double t)
{
    double tau = t - M->drive_t0;
    if (M->excitation == EXCITATION_HARMONIC_FORCE) return M->f_exc;
    if (M->excitation != EXCITATION_BASE_SWEEP) return 0.0;
    if (tau < 0.0) tau = 0.0;
    return tau < M->sweep_duration ? M->f_start + M->sweep_rate_signed * tau : M->f_stop;
}

/* Equations */
void model_clamp_law(double torque, Clamp *clamp);   /* spring = 3 */
void model_point(const Model *M, double t, const double *s, int mode, Point *p);
void model_derivatives(const Model *M, double t, const double *s, int mode, double *ds);
/* The same with the drive given (angular frequency omega, 0 without a drive, and cos, sin of its
   phase): the Co-Simulation integrator carries (cos, sin) as two integrated components rather than
   calling cos and sin at every stage. */
void model_derivatives_drive(const Model *M, const double *s, int mode, double omega, double cos_theta,
                             double sin_theta, double *ds);
void model_event_indicators(const Model *M, const double *s, double *z);
int model_mode_for(const Model *M, double x, double v);
double model_drive_phase(const Model *M, double t);
double model_period_boundary(const Model *M, long n);  /* time at which drive phase = 2 pi n */
int model_has_drive(const Model *M);
void model_latch_period(Model *M);               /* at a period boundary */
/* Discard with a message (and escaped set) once |x| > fraction x_escape; Error if a state is not finite */
Status model_check_escape(Model *M, double fraction);
double model_next_time_event(const Model *M);    /* next period boundary, or a huge number */

/* Partial derivative of a real unknown with respect to a state or input, at the current point. */
Status model_partial(Model *M, unsigned unknown, unsigned known, double *value);

/* Logging */
void model_log(const Model *M, Status status, unsigned category, const char *fmt, ...);

#endif

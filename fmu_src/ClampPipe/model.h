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

#include <stddef.h>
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
    /* time and continuous states */
    double time, start_time;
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
    int escaped;                /* 1 once a softening response has left the potential well */
    double rel_tol;             /* Co-Simulation integrator tolerance */
    double h_next;              /* Co-Simulation integrator: next trial step (s), 0 = choose */
    double x_scale;             /* Co-Simulation integrator: largest |x| so far (m), the absolute error scale */
    /* life cycle and logging */
    LifePhase phase;
    unsigned log_mask;
    LogSink log_sink;
    void *log_env;
    const char *instance_name;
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
double model_drive_frequency(const Model *M, double t);
double model_period_boundary(const Model *M, long n);  /* time at which drive phase = 2 pi n */
int model_has_drive(const Model *M);
void model_latch_period(Model *M);               /* at a period boundary */
Status model_check_escape(Model *M);            /* Discard with a message once |x| escapes */
double model_next_time_event(const Model *M);    /* next period boundary, or a huge number */

/* Partial derivative of a real unknown with respect to a state or input, at the current point. */
Status model_partial(Model *M, unsigned unknown, unsigned known, double *value);

/* Logging */
void model_log(const Model *M, Status status, unsigned category, const char *fmt, ...);
int model_log_category(const char *name, unsigned *bit);

#endif

/*
 * ClampPipe: the clamp-pipe model (equations, spring laws, excitation, variable access).
 * See model.h for the equations. Nothing here knows about an FMI version.
 */
#include <math.h>
#include <stdio.h>
#include <stddef.h>
#include <string.h>
#include "model.h"
#include "fmu_instance.h"

#define PI 3.14159265358979323846264
#define TWO_PI 6.283185307179586476925287

/* ---------------------------------------------------------------------------------------
 * The calibrated clamp law (spring = 3): torque (N m) -> clamp parameters.
 * Derivation, fit and limits: docs/clamp-law.md; Python mirror: classifier/physics/clamp_law.py
 * (a test checks that both give the same parameters over 0.5-12 N m).
 *
 *   P   = tau / (K_NUT D_BOLT)                 bolt preload (N)
 *   lam = 1 / (1 + (P / P_SEAT)^N_SEAT)         unseated fraction of the liner, 1 loose -> 0 tight
 *   k   = K_TIGHT (1 - K_LOOSE_DROP lam)        c = C_TIGHT (1 - C_LOOSE_DROP lam)
 *   b   = B_TIGHT + B_LOOSE lam (softening)     F_c = MU_LINER N_LOOSE lam
 *   s   = S_LOOSE lam (clearance; it acts through k, b and F_c, not as a dead zone)
 * ------------------------------------------------------------------------------------- */
void model_clamp_law(double torque, Clamp *clamp)
{
    double P = torque / (LAW_K_NUT * LAW_D_BOLT);
    double lam = 1.0 / (1.0 + pow(P / LAW_P_SEAT, LAW_N_SEAT));
    clamp->k = LAW_K_TIGHT * (1.0 - LAW_K_LOOSE_DROP * lam);
    clamp->c = LAW_C_TIGHT * (1.0 - LAW_C_LOOSE_DROP * lam);
    clamp->b = LAW_B_TIGHT + LAW_B_LOOSE * lam;
    clamp->F_c = LAW_MU_LINER * LAW_N_LOOSE * lam;
    clamp->v_eps = LAW_V_EPS;
    clamp->gap = LAW_S_LOOSE * lam;
    clamp->x_escape = 0.0;
}

/* ---------------------------------------------------------------------------------------
 * Variables: one table gives name, range and storage of every real parameter and input.
 * ------------------------------------------------------------------------------------- */
typedef enum { KIND_PARAMETER, KIND_TUNABLE, KIND_INPUT } VarKind;

typedef struct {
    unsigned vr;
    const char *name;
    VarKind kind;
    double min, max;
    size_t offset;
} RealVariable;

#define HUGE_LIMIT 1e300
static const RealVariable REALS[] = {
    {VR_M,          "m",          KIND_PARAMETER, 1e-6,  1e6,        offsetof(Model, m)},
    {VR_K,          "k",          KIND_PARAMETER, 0.0,   1e12,       offsetof(Model, k)},
    {VR_C,          "c",          KIND_PARAMETER, 0.0,   1e6,        offsetof(Model, c)},
    {VR_B,          "b",          KIND_PARAMETER, -1e16, 1e16,       offsetof(Model, b)},
    {VR_GAP,        "gap",        KIND_PARAMETER, 0.0,   0.1,        offsetof(Model, gap)},
    {VR_TORQUE,     "torque",     KIND_PARAMETER, 0.5,   15.0,       offsetof(Model, torque)},
    {VR_F0,         "F0",         KIND_TUNABLE  , 0.0,   1e6,        offsetof(Model, F0)},
    {VR_F_EXC,      "f_exc",      KIND_TUNABLE  , 1e-3,  1e5,        offsetof(Model, f_exc)},
    {VR_AMP_G,      "amp_g",      KIND_TUNABLE  , 0.0,   1000.0,     offsetof(Model, amp_g)},
    {VR_F_START,    "f_start",    KIND_TUNABLE  , 1e-3,  1e5,        offsetof(Model, f_start)},
    {VR_F_STOP,     "f_stop",     KIND_TUNABLE  , 1e-3,  1e5,        offsetof(Model, f_stop)},
    {VR_SWEEP_RATE, "sweep_rate", KIND_TUNABLE  , 1e-6,  1e5,        offsetof(Model, sweep_rate)},
    {VR_G_N,        "g_n",        KIND_PARAMETER, 1.0,   100.0,      offsetof(Model, g_n)},
    {VR_F_C,        "F_c",        KIND_PARAMETER, 0.0,   1e6,        offsetof(Model, F_c)},
    {VR_V_EPS,      "v_eps",      KIND_PARAMETER, 1e-9,  10.0,       offsetof(Model, v_eps)},
    {VR_F_IN,       "F_in",       KIND_INPUT,     -HUGE_LIMIT, HUGE_LIMIT, offsetof(Model, F_in)},
    {VR_A_BASE_IN,  "a_base_in",  KIND_INPUT,     -HUGE_LIMIT, HUGE_LIMIT, offsetof(Model, a_base_in)},
};
#define N_REALS (sizeof(REALS) / sizeof(REALS[0]))

static const RealVariable *find_real(unsigned vr)
{
    size_t i;
    for (i = 0; i < N_REALS; i++)
        if (REALS[i].vr == vr) return &REALS[i];
    return NULL;
}

static double *real_slot(Model *M, const RealVariable *var)
{
    return (double *)((char *)M + var->offset);
}

int model_is_integer(unsigned vr)
{
    return vr == VR_SPRING || vr == VR_EXCITATION;
}

void model_defaults(Model *M)
{
    M->m = DEFAULT_M; M->k = DEFAULT_K; M->c = DEFAULT_C; M->b = DEFAULT_B; M->gap = DEFAULT_GAP;
    M->torque = DEFAULT_TORQUE; M->F0 = DEFAULT_F0; M->f_exc = DEFAULT_F_EXC; M->amp_g = DEFAULT_AMP_G;
    M->f_start = DEFAULT_F_START; M->f_stop = DEFAULT_F_STOP; M->sweep_rate = DEFAULT_SWEEP_RATE;
    M->g_n = DEFAULT_G_N; M->F_c = DEFAULT_F_C; M->v_eps = DEFAULT_V_EPS;
    M->spring = DEFAULT_SPRING; M->excitation = DEFAULT_EXCITATION;
    M->F_in = 0.0; M->a_base_in = 0.0;
    M->rel_tol = DEFAULT_REL_TOL;
    M->escaped = 0;
    memset(M->s, 0, sizeof(M->s));
    model_reset_states(M, 0.0);
    model_prepare(M);
}

void model_reset_states(Model *M, double start_time)
{
    M->core.time = start_time;
    M->core.start_time = start_time;
    M->drive_t0 = start_time;
    M->drive_cycles0 = 0.0;
    M->period = 0;
    M->amp_x = M->amp_a = M->amp_F = M->phase_x = 0.0;
    M->h_next = 0.0;
    M->x_scale = 1e-6;
    M->escaped = 0;
    M->mode = 0;
}

Status model_prepare(Model *M)
{
    Clamp *C = &M->clamp;
    if (M->spring == SPRING_CLAMP_LAW) {
        model_clamp_law(M->torque, C);
    } else {
        C->k = M->k;
        C->c = M->c;
        C->b = (M->spring == SPRING_CUBIC) ? M->b : 0.0;
        C->F_c = M->F_c;
        C->v_eps = M->v_eps;
        C->gap = (M->spring == SPRING_CLEARANCE) ? M->gap : 0.0;
        C->x_escape = 0.0;
    }
    C->x_escape = (C->b < 0.0 && C->k > 0.0) ? sqrt(C->k / -C->b) : 0.0;
    M->sweep_rate_signed = M->f_stop >= M->f_start ? M->sweep_rate : -M->sweep_rate;
    M->sweep_duration = fabs(M->f_stop - M->f_start) / M->sweep_rate;
    M->sweep_cycles = M->f_start * M->sweep_duration + 0.5 * M->sweep_rate_signed * M->sweep_duration * M->sweep_duration;
    M->inv_m = 1.0 / M->m;
    M->two_over_v_eps = 2.0 * (1.0 / C->v_eps);
    M->two_F_c_over_m = 2.0 * C->F_c * M->inv_m;
    if (M->spring == SPRING_CLEARANCE)
        M->mode = model_mode_for(M, M->s[S_X], M->s[S_V]);
    return STATUS_OK;
}

/* ---------------------------------------------------------------------------------------
 * Excitation: drive phase and frequency of the internal drives (3: harmonic force,
 * 4: base sine sweep, linear in frequency, holding f_stop once reached).
 * ------------------------------------------------------------------------------------- */
int model_has_drive(const Model *M)
{
    return M->excitation == EXCITATION_HARMONIC_FORCE || M->excitation == EXCITATION_BASE_SWEEP;
}

/* number of drive cycles completed at time t (phase / 2 pi) */
static double drive_cycles(const Model *M, double t)
{
    double tau = t - M->drive_t0;
    if (M->excitation == EXCITATION_HARMONIC_FORCE) return M->drive_cycles0 + M->f_exc * tau;
    if (tau <= M->sweep_duration)
        return M->drive_cycles0 + M->f_start * tau + 0.5 * M->sweep_rate_signed * tau * tau;
    return M->drive_cycles0 + M->sweep_cycles + M->f_stop * (tau - M->sweep_duration);
}

double model_drive_phase(const Model *M, double t)
{
    return model_has_drive(M) ? TWO_PI * drive_cycles(M, t) : 0.0;
}

double model_period_boundary(const Model *M, long n)
{
    double rate = M->sweep_rate_signed, c = (double)n - M->drive_cycles0;   /* cycles into the segment */
    if (M->excitation == EXCITATION_HARMONIC_FORCE) return M->drive_t0 + c / M->f_exc;
    if (c <= M->sweep_cycles) /* root of f_start tau + rate tau^2 / 2 = c, cancellation-free */
        return M->drive_t0 + 2.0 * c / (M->f_start + sqrt(M->f_start * M->f_start + 2.0 * rate * c));
    return M->drive_t0 + M->sweep_duration + (c - M->sweep_cycles) / M->f_stop;
}

double model_next_time_event(const Model *M)
{
    return model_has_drive(M) ? model_period_boundary(M, M->period + 1) : HUGE_LIMIT;
}

/* ---------------------------------------------------------------------------------------
 * The right-hand side.
 * ------------------------------------------------------------------------------------- */
static double spring_stiffness(const Model *M, double x, int mode)
{
    const Clamp *C = &M->clamp;
    if (M->spring != SPRING_CLEARANCE) return C->k + 3.0 * C->b * x * x;
    return mode != 0 ? C->k : 0.0;
}

/* tanh(u) through one exp, as model_forces (model.h) has it: glibc's tanh goes through expm1 and
   costs about twice as much; the absolute error stays below 1e-15 */
static double smooth_sign(double u)
{
    return 1.0 - 2.0 / (1.0 + exp(2.0 * u));
}

static double friction_slope(const Clamp *C, double v)
{
    double th;
    if (C->F_c <= 0.0) return 0.0;
    th = smooth_sign(v / C->v_eps);
    return C->F_c / C->v_eps * (1.0 - th * th);
}

/* Everything at one point, given the drive's angular frequency and (cos, sin) of its phase. */
static void point_with_drive(const Model *M, const double *s, int mode, double omega, double cos_theta,
                             double sin_theta, Point *p)
{
    Forces f;
    model_forces(M, s[S_X], s[S_V], s[S_V] * M->two_over_v_eps, mode, cos_theta, sin_theta, &f);
    p->omega = omega;
    p->cos_theta = cos_theta;
    p->sin_theta = sin_theta;
    p->F_ext = f.F_ext;
    p->a_base = f.a_base;
    p->f_spring = f.f_spring;
    p->f_friction = f.f_friction;
    p->F_support = f.F_support;
    p->a_abs = f.a_abs;
}

void model_point(const Model *M, double t, const double *s, int mode, Point *p)
{
    double omega = TWO_PI * model_drive_frequency(M, t);
    double theta = model_drive_phase(M, t);
    point_with_drive(M, s, mode, omega, omega > 0.0 ? cos(theta) : 1.0, omega > 0.0 ? sin(theta) : 0.0, p);
    p->theta = theta;
}

void model_derivatives_drive(const Model *M, const double *s, int mode, double omega, double cos_theta,
                             double sin_theta, double *ds)
{
    Point p;
    double wc, ws;
    point_with_drive(M, s, mode, omega, cos_theta, sin_theta, &p);
    ds[S_X] = s[S_V];
    ds[S_V] = p.a_abs - p.a_base;
    if (p.omega > 0.0) {
        wc = p.omega * p.cos_theta;
        ws = p.omega * p.sin_theta;
        ds[S_QXC] = s[S_X] * wc;  ds[S_QXS] = s[S_X] * ws;
        ds[S_QAC] = p.a_abs * wc; ds[S_QAS] = p.a_abs * ws;
        ds[S_QFC] = p.F_support * wc; ds[S_QFS] = p.F_support * ws;
    } else {
        ds[S_QXC] = ds[S_QXS] = ds[S_QAC] = ds[S_QAS] = ds[S_QFC] = ds[S_QFS] = 0.0;
    }
}

void model_derivatives(const Model *M, double t, const double *s, int mode, double *ds)
{
    double theta = model_drive_phase(M, t);
    int drive = model_has_drive(M);
    model_derivatives_drive(M, s, mode, TWO_PI * model_drive_frequency(M, t), drive ? cos(theta) : 1.0,
                            drive ? sin(theta) : 0.0, ds);
}

/* ---------------------------------------------------------------------------------------
 * Clearance kinks: event indicators and the piece of the spring that is active.
 * ------------------------------------------------------------------------------------- */
void model_event_indicators(const Model *M, const double *s, double *z)
{
    double d = 0.5 * M->clamp.gap;
    if (M->spring == SPRING_CLEARANCE) {
        z[0] = s[S_X] - d;
        z[1] = s[S_X] + d;
    } else {
        z[0] = z[1] = 1.0;
    }
    z[2] = M->clamp.x_escape > 0.0 ? M->clamp.x_escape - fabs(s[S_X]) : 1.0;
}

/* The relative acceleration v' at rest (v = 0) at x, at M's time and with M's other states. */
static double rest_acceleration(const Model *M, double x)
{
    double s[N_STATES], ds[N_STATES];
    memcpy(s, M->s, sizeof(s));
    s[S_X] = x;
    s[S_V] = 0.0;
    model_derivatives(M, M->core.time, s, 0, ds);
    return ds[S_V];
}

int model_mode_for(const Model *M, double x, double v)
{
    double d = 0.5 * M->clamp.gap, tie = 1e-12 * (d > 0.0 ? d : 1.0), out;
    if (M->spring != SPRING_CLEARANCE) return 0;
    if (x > d + tie) return 1;
    if (x < -d - tie) return -1;
    if (fabs(x - d) > tie && fabs(x + d) > tie) return 0;
    /* on a kink: the side it moves to; at rest, the side its acceleration takes it to (the spring
       force is zero there on both pieces, so the acceleration does not depend on the piece) */
    out = v != 0.0 ? v : rest_acceleration(M, x);
    if (fabs(x - d) <= tie) return out > 0.0 ? 1 : 0;
    return out < 0.0 ? -1 : 0;
}

/* ---------------------------------------------------------------------------------------
 * Drive periods: latch the fundamental over the period that has just ended.
 * The quadratures Q = integral y (cos, sin) dtheta over one period give the fundamental
 * y1 = Y cos(theta + phi) with Y = |Qc - i Qs| / pi and phi = atan2(-Qs, Qc).
 * ------------------------------------------------------------------------------------- */
static double wrap_angle(double a)
{
    while (a > PI) a -= TWO_PI;
    while (a <= -PI) a += TWO_PI;
    return a;
}

void model_latch_period(Model *M)
{
    double *s = M->s, drive_phase;
    M->amp_x = hypot(s[S_QXC], s[S_QXS]) / PI;
    M->amp_a = hypot(s[S_QAC], s[S_QAS]) / PI;
    M->amp_F = hypot(s[S_QFC], s[S_QFS]) / PI;
    /* phase of the response relative to the drive: x / F for a force drive (F0 cos theta),
       a_abs / a_base for a base drive (A sin theta = A cos(theta - pi/2)) */
    if (M->excitation == EXCITATION_BASE_SWEEP) {
        drive_phase = -0.5 * PI;
        M->phase_x = wrap_angle(atan2(-s[S_QAS], s[S_QAC]) - drive_phase);
    } else {
        M->phase_x = wrap_angle(atan2(-s[S_QXS], s[S_QXC]));
    }
    s[S_QXC] = s[S_QXS] = s[S_QAC] = s[S_QAS] = s[S_QFC] = s[S_QFS] = 0.0;
    M->period += 1;
}

Status model_check_escape(Model *M, double fraction)
{
    int i;
    for (i = 0; i < N_STATES; i++) {
        if (!isfinite(M->s[i])) {
            model_log(M, STATUS_ERROR, LOG_ERROR,
                      "state %d is not finite at t = %.9g s: the integration failed", i, M->core.time);
            return STATUS_ERROR;
        }
    }
    if (M->escaped) return STATUS_DISCARD;
    if (M->clamp.x_escape > 0.0 && fabs(M->s[S_X]) > fraction * M->clamp.x_escape) {
        M->escaped = 1;
        model_log(M, STATUS_DISCARD, LOG_DISCARD,
                  "the softening response escaped the potential well at t = %.9g s: |x| = %.6g m "
                  "has reached sqrt(k/|b|) = %.6g m (k = %.6g N/m, b = %.6g N/m3), beyond which the "
                  "spring pushes the pipe away and the motion is unbounded; the model is not valid "
                  "for this excitation", M->core.time, fabs(M->s[S_X]), M->clamp.x_escape, M->clamp.k,
                  M->clamp.b);
        return STATUS_DISCARD;
    }
    return STATUS_OK;
}

/* ---------------------------------------------------------------------------------------
 * The one accessor.
 * ------------------------------------------------------------------------------------- */
Status model_get_real(Model *M, unsigned vr, double *value)
{
    const RealVariable *var = find_real(vr);
    Point p;
    double ds[N_STATES];
    if (var) { *value = *real_slot(M, var); return STATUS_OK; }
    switch (vr) {
    case VR_TIME: *value = M->core.time; return STATUS_OK;
    case VR_X: *value = M->s[S_X]; return STATUS_OK;
    case VR_V: case VR_DER_X: *value = M->s[S_V]; return STATUS_OK;
    case VR_Q_X_C: case VR_Q_X_S: case VR_Q_A_C: case VR_Q_A_S: case VR_Q_F_C: case VR_Q_F_S:
        *value = M->s[S_QXC + (vr - VR_Q_X_C)]; return STATUS_OK;
    case VR_F_DRIVE: *value = model_drive_frequency(M, M->core.time); return STATUS_OK;
    case VR_X_AMP: *value = M->amp_x; return STATUS_OK;
    case VR_A_ABS_AMP: *value = M->amp_a; return STATUS_OK;
    case VR_F_SUPPORT_AMP: *value = M->amp_F; return STATUS_OK;
    case VR_PHASE: *value = M->phase_x; return STATUS_OK;
    case VR_TRANSMISSIBILITY:
        if (M->excitation == EXCITATION_BASE_SWEEP && M->amp_g > 0.0)
            *value = M->amp_a / (M->amp_g * M->g_n);
        else if (M->excitation == EXCITATION_HARMONIC_FORCE && M->F0 > 0.0)
            *value = M->amp_F / M->F0;
        else
            *value = 0.0;
        return STATUS_OK;
    case VR_K_EFF: *value = M->clamp.k; return STATUS_OK;
    case VR_C_EFF: *value = M->clamp.c; return STATUS_OK;
    case VR_B_EFF: *value = M->clamp.b; return STATUS_OK;
    case VR_F_C_EFF: *value = M->clamp.F_c; return STATUS_OK;
    case VR_V_EPS_EFF: *value = M->clamp.v_eps; return STATUS_OK;
    case VR_GAP_EFF: *value = M->clamp.gap; return STATUS_OK;
    case VR_X_ESCAPE: *value = M->clamp.x_escape; return STATUS_OK;
    case VR_F_N: *value = sqrt(M->clamp.k / M->m) / TWO_PI; return STATUS_OK;
    case VR_Z_UPPER: case VR_Z_LOWER: case VR_Z_ESCAPE: {
        double z[N_EVENT_INDICATORS];
        model_event_indicators(M, M->s, z);
        *value = z[vr - VR_Z_UPPER];
        return STATUS_OK;
    }
    default: break;
    }
    model_point(M, M->core.time, M->s, M->mode, &p);
    switch (vr) {
    case VR_A_ABS: *value = p.a_abs; return STATUS_OK;
    case VR_A_BASE: *value = p.a_base; return STATUS_OK;
    case VR_F_SUPPORT: *value = p.F_support; return STATUS_OK;
    case VR_DER_V: *value = p.a_abs - p.a_base; return STATUS_OK;
    default: break;
    }
    if (vr >= VR_DER_Q_X_C && vr <= VR_DER_Q_F_S) {
        model_derivatives(M, M->core.time, M->s, M->mode, ds);
        *value = ds[S_QXC + (vr - VR_DER_Q_X_C)];
        return STATUS_OK;
    }
    model_log(M, STATUS_ERROR, LOG_ERROR, "get: no Float64 variable has value reference %u", vr);
    return STATUS_ERROR;
}

static int may_set_parameter(const Model *M)
{
    return M->core.phase == PHASE_INSTANTIATED || M->core.phase == PHASE_INITIALIZATION;
}

static int may_set_input(const Model *M)
{
    return M->core.phase != PHASE_TERMINATED && M->core.phase != PHASE_ERROR;
}

/* x, v and the quadratures: initial = "exact", so they may be set until initialization ends. */
static int state_index(unsigned vr)
{
    if (vr == VR_X) return S_X;
    if (vr == VR_V) return S_V;
    if (vr >= VR_Q_X_C && vr <= VR_Q_F_S) return S_QXC + (int)(vr - VR_Q_X_C);
    return -1;
}

static const char *const STATE_NAMES[N_STATES] = {"x", "v", "q_x_c", "q_x_s", "q_a_c", "q_a_s", "q_F_c", "q_F_s"};

Status model_set_real(Model *M, unsigned vr, double value)
{
    const RealVariable *var = find_real(vr);
    int si = state_index(vr);
    if (si >= 0) {
        if (fmu_check_value(M, STATE_NAMES[si], value, -HUGE_LIMIT, HUGE_LIMIT) != STATUS_OK) return STATUS_ERROR;
        if (!may_set_parameter(M)) {
            model_log(M, STATUS_ERROR, LOG_ERROR,
                      "set: %s is a state and cannot be set once initialization has ended; its start "
                      "value may be set before (then: setContinuousStates, Model Exchange)", STATE_NAMES[si]);
            return STATUS_ERROR;
        }
        M->s[si] = value;
        if (M->spring == SPRING_CLEARANCE) M->mode = model_mode_for(M, M->s[S_X], M->s[S_V]);
        return STATUS_OK;
    }
    if (!var) {
        if (vr <= VR_MAX)
            model_log(M, STATUS_ERROR, LOG_ERROR,
                      "set: the variable with value reference %u is not a parameter or input and "
                      "cannot be set", vr);
        else
            model_log(M, STATUS_ERROR, LOG_ERROR, "set: no Float64 variable has value reference %u", vr);
        return STATUS_ERROR;
    }
    if (fmu_check_value(M, var->name, value, var->min, var->max) != STATUS_OK) return STATUS_ERROR;
    if (var->kind == KIND_PARAMETER && !may_set_parameter(M)) {
        model_log(M, STATUS_ERROR, LOG_ERROR,
                  "set: %s is a fixed parameter; it may be set only before initialization ends",
                  var->name);
        return STATUS_ERROR;
    }
    if (var->kind == KIND_TUNABLE && !may_set_parameter(M)) {
        if (M->core.phase != PHASE_STEP && M->core.phase != PHASE_EVENT) {
            model_log(M, STATUS_ERROR, LOG_ERROR,
                      "set: %s is a tunable parameter; during a run it may be set in step or event mode only",
                      var->name);
            return STATUS_ERROR;
        }
        /* a new drive segment from now on, with the phase carried over */
        M->drive_cycles0 = drive_cycles(M, M->core.time);
        M->drive_t0 = M->core.time;
    }
    if (var->kind == KIND_INPUT && !may_set_input(M)) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "set: input %s cannot be set after the FMU terminated",
                  var->name);
        return STATUS_ERROR;
    }
    *real_slot(M, var) = value;
    if (var->kind != KIND_INPUT) return model_prepare(M);
    return STATUS_OK;
}

Status model_get_bool(Model *M, unsigned vr, int *value)
{
    if (vr == VR_ESCAPED) { *value = M->escaped != 0; return STATUS_OK; }
    model_log(M, STATUS_ERROR, LOG_ERROR, "get: no Boolean variable has value reference %u", vr);
    return STATUS_ERROR;
}

Status model_set_bool(Model *M, unsigned vr, int value)
{
    (void)value;
    if (vr == VR_ESCAPED)
        model_log(M, STATUS_ERROR, LOG_ERROR, "set: escaped (value reference %u) is an output and cannot be set", vr);
    else
        model_log(M, STATUS_ERROR, LOG_ERROR, "set: no Boolean variable has value reference %u", vr);
    return STATUS_ERROR;
}

Status model_get_int(Model *M, unsigned vr, int *value)
{
    if (vr == VR_SPRING) { *value = M->spring; return STATUS_OK; }
    if (vr == VR_EXCITATION) { *value = M->excitation; return STATUS_OK; }
    model_log(M, STATUS_ERROR, LOG_ERROR, "get: no integer variable has value reference %u", vr);
    return STATUS_ERROR;
}

Status model_set_int(Model *M, unsigned vr, int value)
{
    const char *name = vr == VR_SPRING ? "spring" : vr == VR_EXCITATION ? "excitation" : NULL;
    int hi = vr == VR_SPRING ? 3 : 4;
    if (!name) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "set: no integer variable has value reference %u", vr);
        return STATUS_ERROR;
    }
    if (value < 1 || value > hi) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "set: %s = %d is not one of its values 1..%d",
                  name, value, hi);
        return STATUS_ERROR;
    }
    if (!may_set_parameter(M)) {
        model_log(M, STATUS_ERROR, LOG_ERROR,
                  "set: %s is a fixed parameter; it may be set only before initialization ends", name);
        return STATUS_ERROR;
    }
    if (vr == VR_SPRING) M->spring = value; else M->excitation = value;
    return model_prepare(M);
}

/* ---------------------------------------------------------------------------------------
 * Partial derivatives at the current point, for directional and adjoint derivatives.
 * Knowns: the states x, v (and the quadratures) and the inputs F_in, a_base_in.
 * ------------------------------------------------------------------------------------- */
Status model_partial(Model *M, unsigned unknown, unsigned known, double *value)
{
    const Clamp *C = &M->clamp;
    double x = M->s[S_X], v = M->s[S_V];
    double dFs_dx = spring_stiffness(M, x, M->mode), dFf_dv = friction_slope(C, v);
    /* gradients of a_abs and F_support with respect to (x, v, F_in, a_base_in) */
    double ga[4], gF[4], gx[4] = {1.0, 0.0, 0.0, 0.0};
    const double *g;
    double theta, omega, w;
    int j, q;
    switch (known) {
    case VR_X: j = 0; break;
    case VR_V: j = 1; break;
    case VR_F_IN: j = 2; break;
    case VR_A_BASE_IN: j = 3; break;
    case VR_Q_X_C: case VR_Q_X_S: case VR_Q_A_C: case VR_Q_A_S: case VR_Q_F_C: case VR_Q_F_S:
        j = 4; break;
    default:
        model_log(M, STATUS_ERROR, LOG_ERROR,
                  "derivative: value reference %u is not a state or input (a known)", known);
        return STATUS_ERROR;
    }
    ga[0] = -dFs_dx / M->m;
    ga[1] = -(C->c + dFf_dv) / M->m;
    ga[2] = M->excitation == EXCITATION_FORCE_INPUT ? 1.0 / M->m : 0.0;
    ga[3] = 0.0;
    gF[0] = dFs_dx; gF[1] = C->c + dFf_dv; gF[2] = gF[3] = 0.0;
    if (unknown == VR_X || unknown == VR_V || unknown == VR_DER_X) {
        q = unknown == VR_X ? 0 : 1;
        *value = (j == q) ? 1.0 : 0.0;
        return STATUS_OK;
    }
    if (j == 4) { /* nothing depends on the quadratures */
        if (unknown == VR_A_ABS || unknown == VR_F_SUPPORT || unknown == VR_DER_V ||
            (unknown >= VR_DER_Q_X_C && unknown <= VR_DER_Q_F_S)) { *value = 0.0; return STATUS_OK; }
    } else {
        switch (unknown) {
        case VR_A_ABS: *value = ga[j]; return STATUS_OK;
        case VR_F_SUPPORT: *value = gF[j]; return STATUS_OK;
        case VR_DER_V:
            *value = ga[j] - ((j == 3 && M->excitation == EXCITATION_BASE_INPUT) ? 1.0 : 0.0);
            return STATUS_OK;
        default: break;
        }
        if (unknown >= VR_DER_Q_X_C && unknown <= VR_DER_Q_F_S) {
            theta = model_drive_phase(M, M->core.time);
            omega = model_has_drive(M) ? TWO_PI * model_drive_frequency(M, M->core.time) : 0.0;
            q = (int)(unknown - VR_DER_Q_X_C);   /* pairs (cos, sin) of x, a_abs, F_support */
            w = omega * ((q % 2 == 0) ? cos(theta) : sin(theta));
            g = q / 2 == 0 ? gx : q / 2 == 1 ? ga : gF;
            *value = g[j] * w;
            return STATUS_OK;
        }
    }
    model_log(M, STATUS_ERROR, LOG_ERROR,
              "derivative: value reference %u is not a derivative or output (an unknown)", unknown);
    return STATUS_ERROR;
}

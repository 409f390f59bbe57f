/*
 * ClampPipe: DOP853 integrator with kink location (see integrator.h).
 *
 * Step-size control as in Hairer's dop853: error norm from the 5th- and 3rd-order
 * estimators, h_new = h * clamp(0.9 err^(-1/8), 0.2, 10).
 *
 * A step is bound by the latency of its twelve dependent stages (mostly the friction's exp and
 * division), so the right-hand side is inline and the stages are written out with only the
 * tableau's nonzero coefficients, newest term last (README, Benchmarks).
 *
 * Kinks: a step that ends past one is cut back to it (Hermite root, then real steps); the piece
 * the motion then enters is chosen from v and a, which do not depend on the piece (the force is
 * continuous), so a grazing contact cannot flip the choice back and forth. Steps and kinks per
 * period are capped: Error, never a hang.
 */
#include <math.h>
#include <string.h>
#include "integrator.h"
#include "dop853_tableau.h"

/* hard caps per period of the fastest of drive and natural frequency: Error, never a hang */
#define MAX_STEPS_PER_PERIOD 1000000L
#define MAX_KINKS_PER_PERIOD 1000
#define TWO_PI 6.283185307179586476925287
#define N_Q 6                       /* the quadratures, states S_QXC .. S_QFS */

/* fmax without the call (libm's fmax is not inlined unless NaNs are ruled out): b when a is
   NaN, a when b is */
static inline double max2(double a, double b)
{
    return (a > b || b != b) ? a : b;
}

/* The components the stages integrate: x, v and the drive's (cos theta, sin theta), which are
   set exactly at the start of every step and integrated along it (c' = -w s, s' = w c). */
enum { Y_X, Y_V, Y_C, Y_S, NY };

typedef struct {
    double y0[NY];                  /* the step's start: x, v and the exact drive pair */
    double k[DOP_STAGES + 1][NY];   /* stage derivatives; k[DOP_STAGES] = f at the step's end */
    double q[DOP_STAGES + 1][N_Q];  /* the quadratures' integrands at the stages that weigh in */
    double y1[NY];                  /* the step's end (drive pair as integrated) */
    double q1[N_Q];                 /* the quadratures at the step's end */
} Stage;

/* The right-hand side at one stage point z (time t, friction argument u = 2 z_v / v_eps): fills k
   and, if q is given, the six quadrature integrands y (w cos, w sin) for y = x, a_abs, F_support. */
static inline void stage_rhs(const Model *M, double t, const double *z, double u, double *k, double *q)
{
    Forces f;
    double w = TWO_PI * model_drive_frequency(M, t);
    model_forces(M, z[Y_X], z[Y_V], u, M->mode, z[Y_C], z[Y_S], &f);
    k[Y_X] = z[Y_V];
    k[Y_V] = f.dv;
    k[Y_C] = -w * z[Y_S];
    k[Y_S] = w * z[Y_C];
    if (q) {
        double wc = w * z[Y_C], ws = w * z[Y_S];
        q[0] = z[Y_X] * wc; q[1] = z[Y_X] * ws;
        q[2] = f.a_abs * wc; q[3] = f.a_abs * ws;
        q[4] = f.F_support * wc; q[5] = f.F_support * ws;
    }
}

/* The start of a step from M's state at its time: x, v and the exact drive pair. */
static void start_vector(const Model *M, double *y)
{
    y[Y_X] = M->s[S_X];
    y[Y_V] = M->s[S_V];
    if (model_has_drive(M)) {
        double theta = model_drive_phase(M, M->core.time);
        y[Y_C] = cos(theta);
        y[Y_S] = sin(theta);
    } else {
        y[Y_C] = 1.0;
        y[Y_S] = 0.0;
    }
}

/* f at the start of a step (when there is no first-same-as-last value to take over). */
static void start_rhs(const Model *M, Stage *S)
{
    start_vector(M, S->y0);
    stage_rhs(M, M->core.time, S->y0, S->y0[Y_V] * M->two_over_v_eps, S->k[0], S->q[0]);
}

/* The stages, written out as in Hairer's dop853.f, over the components i = x, v, cos, sin:
   z = y + h (a_s0 k_0 + ...), the stage's older terms first and its newest one last, with h
   folded into that coefficient, since the newest k is what the stage waits for. The friction's
   argument 2 z_v / v_eps is formed the same way, in parallel with z_v rather than after it. */
#define K(j) S->k[j][i]
#define STAGE(s, older)                                                                   \
    do {                                                                                 \
        double hl = h * DOP_A[s][(s) - 1], u;                                            \
        for (i = 0; i < NY; i++) z[i] = (y[i] + h * (older)) + hl * S->k[(s) - 1][i];    \
        i = Y_V;                                                                         \
        u = (y[i] + h * (older)) * tv + (hl * tv) * S->k[(s) - 1][i];                    \
        stage_rhs(M, t + DOP_C[s] * h, z, u, S->k[s], DOP_B[s] != 0.0 ? S->q[s] : NULL); \
    } while (0)
/* sums over the stages that B, E5 and E3 weigh (the same ones: 0 and 5-11) */
#define WEIGHED(W, K) (W[0] * K(0) + W[5] * K(5) + W[6] * K(6) + W[7] * K(7) + W[8] * K(8) + \
                       W[9] * K(9) + W[10] * K(10) + W[11] * K(11))
#define Q(j) S->q[j][i]

/* One trial step of size h from (t, S->y0, f0 = S->k[0], q[0]) and the quadratures Q0; fills
   y1, q1, k[DOP_STAGES]; returns the error norm. */
static double trial_step(const Model *M, double t, const double *Q0, double h, Stage *S)
{
    const double *y = S->y0, tv = M->two_over_v_eps;
    double z[NY], bk[NY], sc[NY], w, err5 = 0.0, err3 = 0.0, den;
    int i;
    STAGE(1, 0.0);
    STAGE(2, DOP_A[2][0] * K(0));
    STAGE(3, DOP_A[3][0] * K(0));
    STAGE(4, DOP_A[4][0] * K(0) + DOP_A[4][2] * K(2));
    STAGE(5, DOP_A[5][0] * K(0) + DOP_A[5][3] * K(3));
    STAGE(6, DOP_A[6][0] * K(0) + DOP_A[6][3] * K(3) + DOP_A[6][4] * K(4));
    STAGE(7, DOP_A[7][0] * K(0) + DOP_A[7][3] * K(3) + DOP_A[7][4] * K(4) + DOP_A[7][5] * K(5));
    STAGE(8, DOP_A[8][0] * K(0) + DOP_A[8][3] * K(3) + DOP_A[8][4] * K(4) + DOP_A[8][5] * K(5) +
             DOP_A[8][6] * K(6));
    STAGE(9, DOP_A[9][0] * K(0) + DOP_A[9][3] * K(3) + DOP_A[9][4] * K(4) + DOP_A[9][5] * K(5) +
             DOP_A[9][6] * K(6) + DOP_A[9][7] * K(7));
    STAGE(10, DOP_A[10][0] * K(0) + DOP_A[10][3] * K(3) + DOP_A[10][4] * K(4) + DOP_A[10][5] * K(5) +
              DOP_A[10][6] * K(6) + DOP_A[10][7] * K(7) + DOP_A[10][8] * K(8));
    STAGE(11, DOP_A[11][0] * K(0) + DOP_A[11][3] * K(3) + DOP_A[11][4] * K(4) + DOP_A[11][5] * K(5) +
              DOP_A[11][6] * K(6) + DOP_A[11][7] * K(7) + DOP_A[11][8] * K(8) + DOP_A[11][9] * K(9));
    for (i = 0; i < NY; i++) { bk[i] = WEIGHED(DOP_B, K); S->y1[i] = y[i] + h * bk[i]; }
    for (i = 0; i < N_Q; i++) S->q1[i] = Q0[i] + h * WEIGHED(DOP_B, Q);
    /* f at the end, the next step's first stage (first same as last) */
    stage_rhs(M, t + h, S->y1, S->y1[Y_V] * M->two_over_v_eps, S->k[DOP_STAGES], S->q[DOP_STAGES]);
    /* error scale: the larger of the value and the largest displacement so far (and the
       velocity it has at the natural frequency), so that zero crossings are not over-resolved;
       the drive pair is of unit size */
    w = sqrt(M->clamp.k * M->inv_m);
    if (!(w > 1.0)) w = 1.0;
    sc[Y_X] = M->rel_tol * max2(M->x_scale, max2(fabs(y[Y_X]), fabs(S->y1[Y_X])));
    sc[Y_V] = M->rel_tol * max2(M->x_scale * w, max2(fabs(y[Y_V]), fabs(S->y1[Y_V])));
    sc[Y_C] = sc[Y_S] = M->rel_tol;
    /* E3 differs from B only at stages 0, 8 and 11 (E3 = B - BHH in dop853.f), so the 3rd-order
       estimate comes from the solution's sum (y1 - y0) / h and three terms */
    for (i = 0; i < NY; i++) {
        double a5 = WEIGHED(DOP_E5, K) / sc[i];
        double a3 = (bk[i] - ((DOP_B[0] - DOP_E3[0]) * K(0) + (DOP_B[8] - DOP_E3[8]) * K(8) +
                              (DOP_B[11] - DOP_E3[11]) * K(11))) / sc[i];
        err5 += a5 * a5;
        err3 += a3 * a3;
    }
    den = err5 + 0.01 * err3;
    return den > 0.0 ? fabs(h) * err5 / sqrt(den * NY) : 0.0;
}

/* Cubic Hermite interpolant of x over the step, s in [0, 1]. */
static double hermite_x(double x0, double f0, double x1, double f1, double h, double s)
{
    double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * x0 + (s3 - 2 * s2 + s) * h * f0 + (-2 * s3 + 3 * s2) * x1 + (s3 - s2) * h * f1;
}

/* The kink the step runs into, judged by where it ends against the active piece of the spring:
   0 upper, 1 lower, -1 none. The active piece is g(x) = sg (x - level) > 0. */
static int crossed_kink(const Model *M, double x, double *level, double *sg)
{
    double d = 0.5 * M->clamp.gap;
    if (M->spring != SPRING_CLEARANCE || d <= 0.0) return -1;
    if (M->mode == 0) {
        if (x > d) { *level = d; *sg = -1.0; return 0; }
        if (x < -d) { *level = -d; *sg = 1.0; return 1; }
        return -1;
    }
    if (M->mode > 0) { *level = d; *sg = 1.0; return x < d ? 0 : -1; }
    *level = -d; *sg = -1.0;
    return x > -d ? 1 : -1;
}

/* Land on the kink the step from (t, y0) over h ran into: the first s in (0, 1] where
   g = sg (x - level) turns negative, from the step's Hermite interpolant, then refined with real
   steps (safeguarded Newton on the bracket). A start within rounding of the kink counts as on it.
   On return S->y1, S->q1 hold the state at t + *h_ev (0: the motion leaves the piece at once). */
static void land_on_kink(const Model *M, double t, const double *Q0, double h, double level, double sg,
                         Stage *S, double *h_ev)
{
    double k0[NY], q0[N_Q], yb[NY], qb[N_Q];
    double x0 = S->y0[Y_X], f0 = S->k[0][Y_X], x1 = S->y1[Y_X], f1 = S->k[DOP_STAGES][Y_X];
    double tol = 1e-13 * fabs(level), lo = 0.0, hi = 1.0, glo = fmax(sg * (x0 - level), 0.0);
    double ghi = sg * (x1 - level), s = 0.5, g, a = 0.0, b = 1.0;
    int it, have = 0;
    memcpy(k0, S->k[0], sizeof(k0));
    memcpy(q0, S->q[0], sizeof(q0));
    memcpy(yb, S->y1, sizeof(yb));
    memcpy(qb, S->q1, sizeof(qb));
    /* Illinois on the Hermite interpolant */
    for (it = 0; it < 60 && hi - lo > 1e-14; it++) {
        s = (lo * ghi - hi * glo) / (ghi - glo);
        if (!(s > lo && s < hi)) s = 0.5 * (lo + hi);
        g = sg * (hermite_x(x0, f0, x1, f1, h, s) - level);
        if (g > 0.0) { lo = s; glo = g; ghi *= 0.5; } else { hi = s; ghi = g; glo *= 0.5; }
    }
    s = hi;
    /* real steps: keep [a, b] with g(a) >= 0 > g(b); Newton on x' = v at the step's end */
    for (it = 0; it < 12 && s > 0.0; it++) {
        double v1;
        memcpy(S->k[0], k0, sizeof(k0));
        memcpy(S->q[0], q0, sizeof(q0));
        trial_step(M, t, Q0, s * h, S);
        g = sg * (S->y1[Y_X] - level);
        if (fabs(g) <= tol) { have = 1; break; }
        if (g > 0.0) a = s;
        else { b = s; memcpy(yb, S->y1, sizeof(yb)); memcpy(qb, S->q1, sizeof(qb)); }
        v1 = sg * h * S->k[DOP_STAGES][Y_X];
        s = v1 != 0.0 ? s - g / v1 : 0.5 * (a + b);
        if (!(s > a && s < b)) s = 0.5 * (a + b);
        if (b - a <= 1e-15) break;
    }
    if (!have) {   /* not converged: the bracket's far end, just past the kink */
        s = b;
        memcpy(S->y1, yb, sizeof(yb));
        memcpy(S->q1, qb, sizeof(qb));
    }
    *h_ev = s * h;
}

/* The piece the motion enters from a point on a kink, by v + a tau / 2 over a short tau: the force
   is continuous across a kink, so a, and the choice, do not depend on the piece it came from. */
static int mode_after_kink(const Model *M, int which, double tau)
{
    double y[NY], k[NY], out;
    start_vector(M, y);
    stage_rhs(M, M->core.time, y, y[Y_V] * M->two_over_v_eps, k, NULL);
    out = y[Y_V] + 0.5 * k[Y_V] * tau;
    if (which == 0) return out > 0.0 ? 1 : 0;
    return out < 0.0 ? -1 : 0;
}

/* The piece by position alone. */
static int mode_at(const Model *M, double x)
{
    double d = 0.5 * M->clamp.gap;
    return x > d ? 1 : (x < -d ? -1 : 0);
}

static void accept(Model *M, double t_new, const Stage *S)
{
    M->s[S_X] = S->y1[Y_X];
    M->s[S_V] = S->y1[Y_V];                 /* the drive pair is set anew each step */
    memcpy(M->s + S_QXC, S->q1, sizeof(S->q1));
    M->core.time = t_new;
    if (fabs(M->s[S_X]) > M->x_scale) M->x_scale = fabs(M->s[S_X]);
}

/* 0.9 err^(-1/8), held to [0.2, 10]: the factor for the next step. err^(1/8) by three square
   roots rather than pow(), which costs some 200 instructions: the next step cannot start
   before its size is known, so this is on the critical path too. */
static double step_factor(double err)
{
    double f;
    if (!(err > 0.0)) return 10.0;
    f = 0.9 / sqrt(sqrt(sqrt(err)));
    return f < 0.2 ? 0.2 : (f > 10.0 ? 10.0 : f);
}

/* What one integrator_advance keeps besides the stages: the caps' period and counts, and the next
   time event. */
typedef struct {
    double w;           /* rad/s: the fastest of drive and natural angular frequency */
    double t_count;     /* s: the caps count steps and kinks from one such period's start to here */
    double t_event;     /* s: the next drive-period boundary (anew after each latch, the only thing that moves it) */
    long steps, kinks;  /* in the caps' current period (steps: every trial) */
    IntegratorCounts *total;
} Run;

/* The outcome of one attempted step. */
enum { STEP_TAKEN, STEP_RETRY, STEP_FAILED };

static void run_start(const Model *M, Run *R, IntegratorCounts *total)
{
    double w = sqrt(M->clamp.k / M->m);
    if (model_has_drive(M)) w = fmax(w, TWO_PI * model_drive_frequency(M, M->core.time));
    if (!(w > 0.0)) w = 1.0;
    R->w = w;
    R->t_count = M->core.time + TWO_PI / w;
    R->t_event = model_next_time_event(M);
    R->steps = R->kinks = 0;
    R->total = total;
    total->steps = total->rejected = total->kinks = 0;
}

/* At a drive-period boundary: latch the period's fundamental, find the next boundary. */
static void latch(Model *M, Run *R)
{
    model_latch_period(M);
    R->t_event = model_next_time_event(M);
}

/* Count a step from t against the cap of its period: Error with a message beyond it. */
static Status count_step(Model *M, Run *R, double t)
{
    if (t > R->t_count) { R->steps = R->kinks = 0; R->t_count = t + TWO_PI / R->w; }
    if (++R->steps <= MAX_STEPS_PER_PERIOD) return STATUS_OK;
    model_log(M, STATUS_ERROR, LOG_ERROR, "integrator: more than %ld steps in one period (%.3g s) at t = %.9g s",
              MAX_STEPS_PER_PERIOD, TWO_PI / R->w, t);
    return STATUS_ERROR;
}

/* An accepted step from t over h that crossed no kink: its end (t_stop when clipped to it), its
   last stage as the next one's first, the next step's size and, on a boundary, the latch. */
static void take_step(Model *M, Run *R, Stage *S, double t, double h, double t_stop, int clipped, double err,
                      double *h_prop)
{
    accept(M, clipped ? t_stop : t + h, S);
    memcpy(S->k[0], S->k[DOP_STAGES], sizeof(S->k[0]));   /* first same as last */
    memcpy(S->q[0], S->q[DOP_STAGES], sizeof(S->q[0]));
    if (!clipped) *h_prop = h * step_factor(err);
    if (clipped && t_stop == R->t_event) latch(M, R);
}

/* An accepted step from t over h that ran into kink `which` (level, sg: crossed_kink): go only as
   far as the kink, then switch the piece. Error with a message beyond the kinks' cap. */
static Status take_kink(Model *M, Run *R, Stage *S, double t, double h, int which, double level, double sg)
{
    double h_ev, x_end = S->y1[Y_X];
    land_on_kink(M, t, M->s + S_QXC, h, level, sg, S, &h_ev);
    if (t + h_ev > t) {
        accept(M, t + h_ev, S);
        M->mode = mode_after_kink(M, which, 1e-6 * h);
    } else {
        M->mode = mode_at(M, x_end);    /* it leaves the piece at once: where the step ended */
    }
    model_log(M, STATUS_OK, LOG_EVENTS, "clearance kink at t = %.12g s, x = %.9g m, mode %d",
              M->core.time, M->s[S_X], M->mode);
    R->total->kinks++;
    if (++R->kinks > MAX_KINKS_PER_PERIOD) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "integrator: more than %d clearance kinks in one period "
                  "(%.3g s) at t = %.9g s (x = %.6g m, v = %.6g m/s): the contact chatters",
                  MAX_KINKS_PER_PERIOD, TWO_PI / R->w, M->core.time, M->s[S_X], M->s[S_V]);
        return STATUS_ERROR;
    }
    start_rhs(M, S);
    return STATUS_OK;
}

/* One step from M->core.time toward t_stop (beyond tiny), proposed *h_prop: taken (up to t_stop or
   a kink), to be retried (rejected, *h_prop smaller, or the piece no longer matched the state), or
   failed (Error with a message; M->h_next kept where a later call may go on). */
static int attempt_step(Model *M, Run *R, Stage *S, double t_stop, double tiny, double *h_prop)
{
    double t = M->core.time, h, err, level, sg;
    int clipped = t + *h_prop >= t_stop - tiny, which;
    h = clipped ? t_stop - t : *h_prop;
    if (h <= tiny) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "integrator: step size %.3g s underflows at t = %.9g s", h, t);
        return STEP_FAILED;
    }
    if (count_step(M, R, t) != STATUS_OK) { M->h_next = *h_prop; return STEP_FAILED; }
    start_vector(M, S->y0);
    err = trial_step(M, t, M->s + S_QXC, h, S);
    if (!isfinite(err)) err = 1e10;
    if (err > 1.0) {                        /* reject and retry smaller */
        *h_prop = h * step_factor(err);         /* < 0.9 for err > 1 */
        R->total->rejected++;
        return STEP_RETRY;
    }
    which = crossed_kink(M, S->y1[Y_X], &level, &sg);
    if (which < 0) {
        take_step(M, R, S, t, h, t_stop, clipped, err, h_prop);
        return STEP_TAKEN;
    }
    if (sg * (S->y0[Y_X] - level) < -1e-10 * fabs(level)) {
        M->mode = mode_at(M, S->y0[Y_X]);    /* the piece no longer matches the state: retry */
        start_rhs(M, S);
        return STEP_RETRY;
    }
    if (take_kink(M, R, S, t, h, which, level, sg) != STATUS_OK) { M->h_next = *h_prop; return STEP_FAILED; }
    return STEP_TAKEN;
}

Status integrator_advance(Model *M, double t_end, IntegratorCounts *counts)
{
    Stage S;
    Run R;
    double h_prop;
    Status status;
    run_start(M, &R, counts);
    h_prop = M->h_next > 0.0 ? M->h_next : 0.05 / R.w;
    start_rhs(M, &S);
    while (M->core.time < t_end) {
        double t = M->core.time, tiny = 1e-13 * max2(1.0, fabs(t));
        double t_stop = R.t_event < t_end ? R.t_event : t_end;
        int outcome;
        if (t_stop - t <= tiny) {              /* reached up to rounding */
            if (t_stop == R.t_event) latch(M, &R);
            if (t_stop == t_end) { M->core.time = t_end; break; }
            continue;
        }
        outcome = attempt_step(M, &R, &S, t_stop, tiny, &h_prop);
        if (outcome == STEP_FAILED) return STATUS_ERROR;
        if (outcome == STEP_RETRY) continue;
        counts->steps++;
        status = model_check_escape(M, 1.0);
        if (status != STATUS_OK) { M->h_next = h_prop; return status; }
    }
    M->h_next = h_prop;
    return STATUS_OK;
}

/*
 * ClampPipe: DOP853 integrator with kink location (see integrator.h).
 * Step-size control as in Hairer's dop853: error norm from the 5th- and 3rd-order
 * estimators, h_new = h * clamp(0.9 err^(-1/8), 0.2, 10).
 */
#include <math.h>
#include <string.h>
#include "integrator.h"
#include "dop853_tableau.h"

/* The integrated vector: the model's states, then the drive's (cos theta, sin theta), which are
   set exactly at the start of every step and integrated along it (c' = -w s, s' = w c). */
#define N (N_STATES + 2)
#define I_COS N_STATES
#define I_SIN (N_STATES + 1)
#define N_CONTROLLED 2                 /* error control on x and v (+ the drive pair); quadratures follow */
#define MAX_STEPS_PER_CALL 100000000L
#define TWO_PI 6.283185307179586476925287

typedef struct {
    double k[DOP_STAGES + 1][N];     /* stage derivatives; k[DOP_STAGES] = f at the step's end */
    double y1[N];
} Stage;

static void rhs(const Model *M, double t, const double *y, double *dy)
{
    double w = TWO_PI * model_drive_frequency(M, t);
    model_derivatives_drive(M, y, M->mode, w, y[I_COS], y[I_SIN], dy);
    dy[I_COS] = -w * y[I_SIN];
    dy[I_SIN] = w * y[I_COS];
}

/* y0 for a step from M's state at its time: the states and the exact drive pair. */
static void start_vector(const Model *M, double *y)
{
    double theta = model_drive_phase(M, M->time);
    int drive = model_has_drive(M);
    memcpy(y, M->s, sizeof(M->s));
    y[I_COS] = drive ? cos(theta) : 1.0;
    y[I_SIN] = drive ? sin(theta) : 0.0;
}

/* One trial step of size h from (t, y, f0 = S->k[0]); fills y1, k[DOP_STAGES]; returns the error norm.
   The right-hand side depends on x, v and the drive pair only, so the stages need just those;
   the quadratures are summed once with the weights of the solution. */
static double trial_step(const Model *M, double t, const double *y, double h, Stage *S)
{
    double z[N], sc, w, err5 = 0.0, err3 = 0.0, den;
    int s, j, i;
    memcpy(z, y, sizeof(z));
    for (s = 1; s < DOP_STAGES; s++) {
        double ax = 0.0, av = 0.0, ac = 0.0, as = 0.0;
        for (j = 0; j < s; j++) {
            double a = DOP_A[s][j];
            ax += a * S->k[j][S_X]; av += a * S->k[j][S_V];
            ac += a * S->k[j][I_COS]; as += a * S->k[j][I_SIN];
        }
        z[S_X] = y[S_X] + h * ax;
        z[S_V] = y[S_V] + h * av;
        z[I_COS] = y[I_COS] + h * ac;
        z[I_SIN] = y[I_SIN] + h * as;
        rhs(M, t + DOP_C[s] * h, z, S->k[s]);
    }
    for (i = 0; i < N; i++) {
        double acc = 0.0;
        for (j = 0; j < DOP_STAGES; j++) acc += DOP_B[j] * S->k[j][i];
        S->y1[i] = y[i] + h * acc;
    }
    rhs(M, t + h, S->y1, S->k[DOP_STAGES]);
    /* error scale: the larger of the value and the largest displacement so far (and the
       velocity it has at the natural frequency), so that zero crossings are not over-resolved */
    w = sqrt(M->clamp.k / M->m);
    if (!(w > 1.0)) w = 1.0;
    for (i = 0; i < N_CONTROLLED; i++) {
        double a5 = 0.0, a3 = 0.0;
        for (j = 0; j <= DOP_STAGES; j++) { a5 += DOP_E5[j] * S->k[j][i]; a3 += DOP_E3[j] * S->k[j][i]; }
        sc = M->rel_tol * fmax(i == 0 ? M->x_scale : M->x_scale * w, fmax(fabs(y[i]), fabs(S->y1[i])));
        err5 += (a5 / sc) * (a5 / sc);
        err3 += (a3 / sc) * (a3 / sc);
    }
    for (i = I_COS; i <= I_SIN; i++) {   /* the drive pair, of unit size */
        double a5 = 0.0, a3 = 0.0;
        for (j = 0; j <= DOP_STAGES; j++) { a5 += DOP_E5[j] * S->k[j][i]; a3 += DOP_E3[j] * S->k[j][i]; }
        sc = M->rel_tol;
        err5 += (a5 / sc) * (a5 / sc);
        err3 += (a3 / sc) * (a3 / sc);
    }
    den = err5 + 0.01 * err3;
    return den > 0.0 ? fabs(h) * err5 / sqrt(den * (N_CONTROLLED + 2)) : 0.0;
}

/* Cubic Hermite interpolant of x over the step, s in [0, 1]. */
static double hermite_x(const double *y0, const double *f0, const double *y1, const double *f1, double h, double s)
{
    double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * y0[S_X] + (s3 - 2 * s2 + s) * h * f0[S_X] +
           (-2 * s3 + 3 * s2) * y1[S_X] + (s3 - s2) * h * f1[S_X];
}

/* The kink the step runs into, judged by where it ends against the active piece of the
   spring (so that a step leaving a kink it has just landed on is no crossing): 0 upper,
   1 lower, -1 none; *level is the kink's x. */
static int crossed_kink(const Model *M, const double *y1, double *level)
{
    double d = 0.5 * M->clamp.gap, x = y1[S_X];
    if (M->spring != SPRING_CLEARANCE || d <= 0.0) return -1;
    if (M->mode == 0) {
        if (x > d) { *level = d; return 0; }
        if (x < -d) { *level = -d; return 1; }
        return -1;
    }
    if (M->mode > 0 && x < d) { *level = d; return 0; }
    if (M->mode < 0 && x > -d) { *level = -d; return 1; }
    return -1;
}

/* Land on the kink: secant iteration on real steps from (t, y0), started from the Hermite root.
   On return S->y1 holds the state at t + *h_ev, on the kink to rounding. */
static void land_on_kink(const Model *M, double t, const double *y0, double h, double level, Stage *S, double *h_ev)
{
    double f0[N], f1[N], y1[N], lo = 0.0, hi = 1.0, glo = y0[S_X] - level, ghi, s = 0.5, g;
    int it;
    memcpy(f0, S->k[0], sizeof(f0));
    memcpy(f1, S->k[DOP_STAGES], sizeof(f1));
    memcpy(y1, S->y1, sizeof(y1));
    ghi = y1[S_X] - level;
    if ((glo > 0.0) == (ghi > 0.0)) {   /* the step starts on the kink (to rounding): no step */
        memcpy(S->y1, y0, sizeof(S->y1));
        *h_ev = 0.0;
        return;
    }
    /* Illinois on the Hermite interpolant */
    for (it = 0; it < 60; it++) {
        s = (lo * ghi - hi * glo) / (ghi - glo);
        if (!(s > lo && s < hi)) s = 0.5 * (lo + hi);
        g = hermite_x(y0, f0, y1, f1, h, s) - level;
        if ((g > 0.0) == (glo > 0.0)) { lo = s; glo = g; ghi *= 0.5; } else { hi = s; ghi = g; glo *= 0.5; }
        if (hi - lo < 1e-14) break;
    }
    /* secant on real steps */
    {
        double sa = 0.0, ga = y0[S_X] - level, sb = s, gb;
        for (it = 0; it < 8; it++) {
            memcpy(S->k[0], f0, sizeof(f0));
            trial_step(M, t, y0, sb * h, S);
            gb = S->y1[S_X] - level;
            if (fabs(gb) <= 1e-13 * fabs(level) || gb == ga) break;
            {
                double sn = sb - gb * (sb - sa) / (gb - ga);
                sa = sb; ga = gb;
                sb = fmin(fmax(sn, 1e-12), 1.0);
            }
        }
        *h_ev = sb * h;
    }
}

static void accept(Model *M, double t_new, const Stage *S)
{
    memcpy(M->s, S->y1, sizeof(M->s));      /* the states; the drive pair is set anew each step */
    M->time = t_new;
    if (fabs(M->s[S_X]) > M->x_scale) M->x_scale = fabs(M->s[S_X]);
}

static double grow(double err)
{
    return err > 0.0 ? fmin(10.0, fmax(0.2, 0.9 * pow(err, -1.0 / 8.0))) : 10.0;
}

Status integrator_advance(Model *M, double t_end)
{
    Stage S;
    double h, h_prop, t, t_stop, t_event, y0[N], err, w, tiny, level;
    long steps = 0;
    int clipped, which;
    Status status;

    w = sqrt(M->clamp.k / M->m);
    if (model_has_drive(M)) w = fmax(w, TWO_PI * model_drive_frequency(M, M->time));
    if (!(w > 0.0)) w = 1.0;
    h_prop = M->h_next > 0.0 ? M->h_next : 0.05 / w;
    start_vector(M, y0);
    rhs(M, M->time, y0, S.k[0]);

    while (M->time < t_end) {
        t = M->time;
        tiny = 1e-13 * fmax(1.0, fabs(t));
        t_event = model_next_time_event(M);
        t_stop = t_event < t_end ? t_event : t_end;
        if (t_stop - t <= tiny) {              /* reached up to rounding */
            if (t_stop == t_event) model_latch_period(M);
            if (t_stop == t_end) { M->time = t_end; break; }
            continue;
        }
        clipped = t + h_prop >= t_stop - tiny;
        h = clipped ? t_stop - t : h_prop;
        if (h <= tiny) {
            model_log(M, STATUS_ERROR, LOG_ERROR, "integrator: step size %.3g s underflows at t = %.9g s", h, t);
            return STATUS_ERROR;
        }
        if (++steps > MAX_STEPS_PER_CALL) {
            model_log(M, STATUS_ERROR, LOG_ERROR, "integrator: more than %ld steps in one call at t = %.9g s",
                      MAX_STEPS_PER_CALL, t);
            return STATUS_ERROR;
        }
        start_vector(M, y0);
        err = trial_step(M, t, y0, h, &S);
        if (!isfinite(err)) err = 1e10;
        if (err > 1.0) {                        /* reject and retry smaller */
            h_prop = h * fmax(0.2, 0.9 * pow(err, -1.0 / 8.0));
            continue;
        }
        which = crossed_kink(M, S.y1, &level);
        if (which >= 0) {                       /* go only as far as the kink, then switch the piece */
            double h_ev;
            land_on_kink(M, t, y0, h, level, &S, &h_ev);
            if (h_ev > 0.0) accept(M, t + h_ev, &S);
            M->mode = which == 0 ? (M->s[S_V] > 0.0 ? 1 : 0) : (M->s[S_V] < 0.0 ? -1 : 0);
            model_log(M, STATUS_OK, LOG_EVENTS, "clearance kink at t = %.12g s, x = %.9g m, mode %d",
                      M->time, M->s[S_X], M->mode);
            start_vector(M, y0);
            rhs(M, M->time, y0, S.k[0]);
        } else {
            accept(M, clipped ? t_stop : t + h, &S);
            memcpy(S.k[0], S.k[DOP_STAGES], sizeof(S.k[0]));   /* first same as last */
            if (!clipped) h_prop = h * grow(err);
            if (clipped && t_stop == t_event) model_latch_period(M);
        }
        status = model_check_escape(M);
        if (status != STATUS_OK) { M->h_next = h_prop; return status; }
    }
    M->h_next = h_prop;
    return STATUS_OK;
}

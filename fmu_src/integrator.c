/*
 * ClampPipe: Dormand-Prince 5(4) integrator with event location (see integrator.h).
 * Coefficients: Dormand & Prince (1980); dense output: Hairer, Norsett & Wanner,
 * Solving ODEs I, Sec. II.6.
 */
#include <math.h>
#include <string.h>
#include "integrator.h"

#define N N_STATES
#define N_CONTROLLED 2            /* error control on x and v; quadratures follow them */
#define MAX_STEPS_PER_CALL 100000000L

static const double C2 = 1.0 / 5, C3 = 3.0 / 10, C4 = 4.0 / 5, C5 = 8.0 / 9;
static const double A21 = 1.0 / 5;
static const double A31 = 3.0 / 40, A32 = 9.0 / 40;
static const double A41 = 44.0 / 45, A42 = -56.0 / 15, A43 = 32.0 / 9;
static const double A51 = 19372.0 / 6561, A52 = -25360.0 / 2187, A53 = 64448.0 / 6561,
                    A54 = -212.0 / 729;
static const double A61 = 9017.0 / 3168, A62 = -355.0 / 33, A63 = 46732.0 / 5247,
                    A64 = 49.0 / 176, A65 = -5103.0 / 18656;
static const double A71 = 35.0 / 384, A73 = 500.0 / 1113, A74 = 125.0 / 192,
                    A75 = -2187.0 / 6784, A76 = 11.0 / 84;
static const double E1 = 71.0 / 57600, E3 = -71.0 / 16695, E4 = 71.0 / 1920,
                    E5 = -17253.0 / 339200, E6 = 22.0 / 525, E7 = -1.0 / 40;
static const double D1 = -12715105075.0 / 11282082432.0, D3 = 87487479700.0 / 32700410799.0,
                    D4 = -10690763975.0 / 1880347072.0, D5 = 701980252875.0 / 199316789632.0,
                    D6 = -1453857185.0 / 822651844.0, D7 = 69997945.0 / 29380423.0;

typedef struct {
    double k1[N], k2[N], k3[N], k4[N], k5[N], k6[N], k7[N];
    double y1[N], err[N];
    double r1[N], r2[N], r3[N], r4[N], r5[N];   /* dense output */
} Stage;

/* One trial step of size h from (t, y); y1, err and k7 (= f at the end) are filled. */
static void trial_step(const Model *M, double t, const double *y, double h, Stage *S)
{
    double z[N];
    int i;
    for (i = 0; i < N; i++) z[i] = y[i] + h * A21 * S->k1[i];
    model_derivatives(M, t + C2 * h, z, M->mode, S->k2);
    for (i = 0; i < N; i++) z[i] = y[i] + h * (A31 * S->k1[i] + A32 * S->k2[i]);
    model_derivatives(M, t + C3 * h, z, M->mode, S->k3);
    for (i = 0; i < N; i++) z[i] = y[i] + h * (A41 * S->k1[i] + A42 * S->k2[i] + A43 * S->k3[i]);
    model_derivatives(M, t + C4 * h, z, M->mode, S->k4);
    for (i = 0; i < N; i++)
        z[i] = y[i] + h * (A51 * S->k1[i] + A52 * S->k2[i] + A53 * S->k3[i] + A54 * S->k4[i]);
    model_derivatives(M, t + C5 * h, z, M->mode, S->k5);
    for (i = 0; i < N; i++)
        z[i] = y[i] + h * (A61 * S->k1[i] + A62 * S->k2[i] + A63 * S->k3[i] + A64 * S->k4[i] +
                           A65 * S->k5[i]);
    model_derivatives(M, t + h, z, M->mode, S->k6);
    for (i = 0; i < N; i++)
        S->y1[i] = y[i] + h * (A71 * S->k1[i] + A73 * S->k3[i] + A74 * S->k4[i] + A75 * S->k5[i] +
                               A76 * S->k6[i]);
    model_derivatives(M, t + h, S->y1, M->mode, S->k7);
    for (i = 0; i < N; i++)
        S->err[i] = h * (E1 * S->k1[i] + E3 * S->k3[i] + E4 * S->k4[i] + E5 * S->k5[i] +
                         E6 * S->k6[i] + E7 * S->k7[i]);
}

static double error_norm(const Model *M, const double *y0, const Stage *S)
{
    /* absolute scale: a micrometre and the velocity it has at the natural frequency */
    double w = sqrt(M->clamp.k / M->m), scale[N_CONTROLLED], sum = 0.0, sc, e;
    int i;
    if (!(w > 1.0)) w = 1.0;
    scale[0] = 1e-6;
    scale[1] = 1e-6 * w;
    for (i = 0; i < N_CONTROLLED; i++) {
        sc = M->rel_tol * (scale[i] + fmax(fabs(y0[i]), fabs(S->y1[i])));
        e = S->err[i] / sc;
        sum += e * e;
    }
    return sqrt(sum / N_CONTROLLED);
}

static void prepare_dense(const double *y0, double h, Stage *S)
{
    int i;
    for (i = 0; i < N; i++) {
        double dy = S->y1[i] - y0[i], bspl = h * S->k1[i] - dy;
        S->r1[i] = y0[i];
        S->r2[i] = dy;
        S->r3[i] = bspl;
        S->r4[i] = dy - h * S->k7[i] - bspl;
        S->r5[i] = h * (D1 * S->k1[i] + D3 * S->k3[i] + D4 * S->k4[i] + D5 * S->k5[i] +
                        D6 * S->k6[i] + D7 * S->k7[i]);
    }
}

static double dense_x(const Stage *S, double s)
{
    double s1 = 1.0 - s;
    return S->r1[S_X] + s * (S->r2[S_X] + s1 * (S->r3[S_X] + s * (S->r4[S_X] + s1 * S->r5[S_X])));
}

/* First kink crossed within the accepted step: fraction s in (0, 1] of the step, or -1. */
static double locate_kink(const Model *M, const double *y0, const Stage *S, int *which)
{
    double z0[N_EVENT_INDICATORS], z1[N_EVENT_INDICATORS], best = -1.0, d = 0.5 * M->clamp.gap;
    int j;
    if (M->spring != SPRING_CLEARANCE || d <= 0.0) return -1.0;
    model_event_indicators(M, y0, z0);
    model_event_indicators(M, S->y1, z1);
    for (j = 0; j < N_EVENT_INDICATORS; j++) {
        double lo = 0.0, hi = 1.0, glo = z0[j], ghi = z1[j], level = j == 0 ? d : -d, s = 1.0;
        int it;
        if (glo == 0.0 || (glo > 0.0) == (ghi > 0.0)) continue;
        /* Illinois regula falsi on the dense output, then bisection polish */
        for (it = 0; it < 100; it++) {
            double g;
            s = (lo * ghi - hi * glo) / (ghi - glo);
            if (!(s > lo && s < hi)) s = 0.5 * (lo + hi);
            g = dense_x(S, s) - level;
            if ((g > 0.0) == (glo > 0.0)) { lo = s; glo = g; ghi *= 0.5; }
            else { hi = s; ghi = g; glo *= 0.5; }
            if (hi - lo < 1e-15 || fabs(g) <= 1e-15 * d) break;
        }
        s = hi;   /* just past the kink */
        if (best < 0.0 || s < best) { best = s; *which = j; }
    }
    return best;
}

static void accept(Model *M, double t_new, const Stage *S)
{
    memcpy(M->s, S->y1, sizeof(M->s));
    M->time = t_new;
}

static void start_derivative(const Model *M, Stage *S)
{
    model_derivatives(M, M->time, M->s, M->mode, S->k1);
}

Status integrator_advance(Model *M, double t_end)
{
    Stage S;
    double h, h_prop, t, t_stop, t_event, y0[N], err, w, s_ev, tiny;
    long steps = 0;
    int which = 0, clipped;
    Status status;

    w = sqrt(M->clamp.k / M->m);
    if (model_has_drive(M)) w = fmax(w, 6.283185307179586 * model_drive_frequency(M, M->time));
    if (!(w > 0.0)) w = 1.0;
    h_prop = M->h_next > 0.0 ? M->h_next : 0.01 / w;
    start_derivative(M, &S);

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
            model_log(M, STATUS_ERROR, LOG_ERROR,
                      "integrator: step size %.3g s underflows at t = %.9g s", h, t);
            return STATUS_ERROR;
        }
        if (++steps > MAX_STEPS_PER_CALL) {
            model_log(M, STATUS_ERROR, LOG_ERROR,
                      "integrator: more than %ld steps in one call at t = %.9g s", MAX_STEPS_PER_CALL, t);
            return STATUS_ERROR;
        }
        memcpy(y0, M->s, sizeof(y0));
        trial_step(M, t, y0, h, &S);
        err = error_norm(M, y0, &S);
        if (!isfinite(err)) err = 1e10;
        if (err > 1.0) {                        /* reject and retry smaller */
            h_prop = h * fmax(0.2, 0.9 * pow(err, -0.2));
            continue;
        }
        /* accepted: if a kink lies inside the step, go only as far as the kink */
        prepare_dense(y0, h, &S);
        s_ev = locate_kink(M, y0, &S, &which);
        if (s_ev > 0.0 && s_ev < 1.0) {
            double h_ev = s_ev * h;
            trial_step(M, t, y0, h_ev, &S);
            accept(M, t + h_ev, &S);
            M->mode = which == 0 ? (M->s[S_V] > 0.0 ? 1 : 0) : (M->s[S_V] < 0.0 ? -1 : 0);
            model_log(M, STATUS_OK, LOG_EVENTS, "clearance kink at t = %.12g s, x = %.9g m, mode %d",
                      M->time, M->s[S_X], M->mode);
            start_derivative(M, &S);
        } else {
            accept(M, clipped ? t_stop : t + h, &S);
            if (s_ev == 1.0) {                  /* the kink is the end of the step */
                M->mode = model_mode_for(M, M->s[S_X], M->s[S_V]);
                start_derivative(M, &S);
            } else {
                memcpy(S.k1, S.k7, sizeof(S.k1));   /* first same as last */
            }
            if (!clipped) h_prop = h * (err > 0.0 ? fmin(5.0, fmax(0.2, 0.9 * pow(err, -0.2))) : 5.0);
            if (clipped && t_stop == t_event) model_latch_period(M);
        }
        status = model_check_escape(M);
        if (status != STATUS_OK) { M->h_next = h_prop; return status; }
    }
    M->h_next = h_prop;
    return STATUS_OK;
}

/*
 * EngineCasing: the equations (shaft schedule, orders, multisine noise) and the one accessor.
 * See model.h for the equations. Nothing here knows about an FMI version.
 */
#include <math.h>
#include "model.h"
#include "fmu_instance.h"

#define TWO_PI 6.283185307179586476925287

/* ---------------------------------------------------------------------------------------
 * Variables: one table gives name, range and storage of every parameter.
 * ------------------------------------------------------------------------------------- */
typedef struct {
    unsigned vr;
    const char *name;
    double min, max;
    size_t offset;
} Variable;

#define PAR(field) offsetof(Parameters, field)
static const Variable REALS[] = {
    {VR_F_SHAFT_START,      "f_shaft_start",      0.0,     1e5,     PAR(f_shaft_start)},
    {VR_F_SHAFT_STOP,       "f_shaft_stop",       0.0,     1e5,     PAR(f_shaft_stop)},
    {VR_RUN_UP_RATE,        "run_up_rate",        1e-6,    1e6,     PAR(run_up_rate)},
    {VR_RUN_UP_START,       "run_up_start",       0.0,     1e6,     PAR(run_up_start)},
    {VR_AMP_1X,             "amp_1x",             0.0,     1e6,     PAR(amp_1x)},
    {VR_AMP_2X,             "amp_2x",             0.0,     1e6,     PAR(amp_2x)},
    {VR_F_REF,              "f_ref",              1e-3,    1e5,     PAR(f_ref)},
    {VR_AMPLITUDE_EXPONENT, "amplitude_exponent", 0.0,     4.0,     PAR(amplitude_exponent)},
    {VR_PHASE_2X,           "phase_2x",           -TWO_PI, TWO_PI,  PAR(phase_2x)},
    {VR_NOISE_RMS,          "noise_rms",          0.0,     1e6,     PAR(noise_rms)},
    {VR_NOISE_F_LOW,        "noise_f_low",        1e-6,    1e6,     PAR(noise_f_low)},
    {VR_NOISE_F_HIGH,       "noise_f_high",       1e-6,    1e6,     PAR(noise_f_high)},
};
static const Variable INTS[] = {
    {VR_NOISE_COMPONENTS,   "noise_components",   0,       MAX_NOISE_COMPONENTS, PAR(noise_components)},
    {VR_SEED,               "seed",               0,       MAX_SEED,             PAR(seed)},
};
#define N_REALS (sizeof(REALS) / sizeof(REALS[0]))
#define N_INTS (sizeof(INTS) / sizeof(INTS[0]))

static const Variable *find(const Variable *table, size_t n, unsigned vr)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (table[i].vr == vr) return &table[i];
    return NULL;
}

#define REAL_SLOT(p, var) ((double *)((char *)(p) + (var)->offset))
#define INT_SLOT(p, var) ((int *)((char *)(p) + (var)->offset))

void model_defaults(Model *M)
{
    Parameters *p = &M->p;
    p->f_shaft_start = DEFAULT_F_SHAFT_START; p->f_shaft_stop = DEFAULT_F_SHAFT_STOP;
    p->run_up_rate = DEFAULT_RUN_UP_RATE; p->run_up_start = DEFAULT_RUN_UP_START;
    p->amp_1x = DEFAULT_AMP_1X; p->amp_2x = DEFAULT_AMP_2X; p->f_ref = DEFAULT_F_REF;
    p->amplitude_exponent = DEFAULT_AMPLITUDE_EXPONENT; p->phase_2x = DEFAULT_PHASE_2X;
    p->noise_rms = DEFAULT_NOISE_RMS; p->noise_f_low = DEFAULT_NOISE_F_LOW; p->noise_f_high = DEFAULT_NOISE_F_HIGH;
    p->noise_components = DEFAULT_NOISE_COMPONENTS; p->seed = DEFAULT_SEED;
    M->core.time = M->core.start_time = 0.0;
    M->prepared = 0;
    M->cache_ok = 0;
}

/* ---------------------------------------------------------------------------------------
 * Checks, derived values and the multisine table.
 * ------------------------------------------------------------------------------------- */
Status model_check(const Model *M, const Parameters *p)
{
    size_t i;
    for (i = 0; i < N_REALS; i++) {
        double v = *REAL_SLOT(p, &REALS[i]);
        if (!isfinite(v) || v < REALS[i].min || v > REALS[i].max) {
            model_log(M, STATUS_ERROR, LOG_ERROR, "%s = %.9g is outside its range [%g, %g]",
                      REALS[i].name, v, REALS[i].min, REALS[i].max);
            return STATUS_ERROR;
        }
    }
    for (i = 0; i < N_INTS; i++) {
        int v = *INT_SLOT(p, &INTS[i]);
        if (v < INTS[i].min || v > INTS[i].max) {
            model_log(M, STATUS_ERROR, LOG_ERROR, "%s = %d is outside its range [%.0f, %.0f]",
                      INTS[i].name, v, INTS[i].min, INTS[i].max);
            return STATUS_ERROR;
        }
    }
    if (!(p->noise_f_low < p->noise_f_high)) {
        model_log(M, STATUS_ERROR, LOG_ERROR,
                  "noise_f_low = %.9g Hz must be below noise_f_high = %.9g Hz", p->noise_f_low, p->noise_f_high);
        return STATUS_ERROR;
    }
    return STATUS_OK;
}

uint64_t model_splitmix64(uint64_t *state)
{
    uint64_t z = (*state += UINT64_C(0x9E3779B97F4A7C15));
    z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
    return z ^ (z >> 31);
}

double model_uniform(uint64_t *state)
{
    return (double)(model_splitmix64(state) >> 11) * (1.0 / 9007199254740992.0);   /* 2^-53 */
}

Status model_prepare(Model *M)
{
    const Parameters *p = &M->p;
    int j, n = p->noise_components;
    uint64_t state = (uint64_t)p->seed;
    double df;
    M->cache_ok = 0;
    if (model_check(M, p) != STATUS_OK) { M->prepared = 0; return STATUS_ERROR; }
    M->sweep_sign = p->f_shaft_stop > p->f_shaft_start ? 1.0 : p->f_shaft_stop < p->f_shaft_start ? -1.0 : 0.0;
    M->ramp_duration = fabs(p->f_shaft_stop - p->f_shaft_start) / p->run_up_rate;
    M->ramp_cycles = 0.5 * (p->f_shaft_start + p->f_shaft_stop) * M->ramp_duration;
    if (n > M->noise_capacity) {
        double *table = (double *)M->core.alloc(M->core.mem_env, 2 * (size_t)n, sizeof(double));
        if (!table) {
            model_log(M, STATUS_ERROR, LOG_ERROR, "noise_components = %d: out of memory for the multisine", n);
            M->prepared = 0;
            return STATUS_ERROR;
        }
        model_release(M);
        M->noise_f = table;
        M->noise_p = table + n;
        M->noise_capacity = n;
    } else if (M->noise_f) {
        M->noise_p = M->noise_f + n;   /* reuse the allocation: both halves of n entries */
    }
    df = n > 0 ? (p->noise_f_high - p->noise_f_low) / n : 0.0;
    for (j = 0; j < n; j++) {
        double u = model_uniform(&state);
        M->noise_p[j] = model_uniform(&state);
        M->noise_f[j] = p->noise_f_low + (j + u) * df;
    }
    M->noise_n = n;
    M->noise_gain = (n > 0 && p->noise_rms > 0.0) ? p->noise_rms * sqrt(2.0 / n) : 0.0;
    M->prepared = 1;
    return STATUS_OK;
}

void model_release(Model *M)
{
    if (M->noise_f && M->core.dealloc) M->core.dealloc(M->core.mem_env, M->noise_f);
    M->noise_f = M->noise_p = NULL;
    M->noise_n = M->noise_capacity = 0;
    M->prepared = 0;
    M->cache_ok = 0;
}

/* ---------------------------------------------------------------------------------------
 * The equations. The shaft: f = f_start before t0 = run_up_start, a ramp of slope
 * sweep_sign * rate for ramp_duration, then f_stop. Its revolutions c = theta / 2 pi:
 *   t < t0:               f_start t
 *   0 <= tau < T_ramp:    f_start t + rate_signed tau^2 / 2                 (tau = t - t0)
 *   tau >= T_ramp:        f_start t0 + (f_start + f_stop) T_ramp / 2 + f_stop (tau - T_ramp)
 * The cosines take the fractional part of their argument in revolutions (exactly the same
 * value, evaluated where cos is most accurate).
 * ------------------------------------------------------------------------------------- */
static double frac(double x) { return x - floor(x); }

double model_shaft_frequency(const Model *M, double t)
{
    const Parameters *p = &M->p;
    double tau = t - p->run_up_start;
    if (tau < 0.0) return p->f_shaft_start;
    if (tau < M->ramp_duration) return p->f_shaft_start + M->sweep_sign * p->run_up_rate * tau;
    return p->f_shaft_stop;
}

double model_shaft_cycles(const Model *M, double t)
{
    const Parameters *p = &M->p;
    double tau = t - p->run_up_start;
    if (tau < 0.0) return p->f_shaft_start * t;
    if (tau < M->ramp_duration) return p->f_shaft_start * t + 0.5 * M->sweep_sign * p->run_up_rate * tau * tau;
    return p->f_shaft_start * p->run_up_start + M->ramp_cycles + p->f_shaft_stop * (tau - M->ramp_duration);
}

double model_noise(const Model *M, double t)
{
    double sum = 0.0;
    int j;
    if (M->noise_gain == 0.0) return 0.0;
    for (j = 0; j < M->noise_n; j++) sum += cos(TWO_PI * frac(M->noise_f[j] * t + M->noise_p[j]));
    return M->noise_gain * sum;
}

void model_outputs(const Model *M, double t, Outputs *o)
{
    const Parameters *p = &M->p;
    double c = model_shaft_cycles(M, t);
    double scale;
    o->f_shaft = model_shaft_frequency(M, t);
    o->theta_shaft = TWO_PI * c;
    scale = pow(o->f_shaft / p->f_ref, p->amplitude_exponent);
    o->a_1x = p->amp_1x * scale * cos(TWO_PI * frac(c));
    o->a_2x = p->amp_2x * scale * cos(TWO_PI * frac(2.0 * c) + p->phase_2x);
    o->a_noise = model_noise(M, t);
    o->a_casing = o->a_1x + o->a_2x + o->a_noise;
}

/* ---------------------------------------------------------------------------------------
 * The one accessor.
 * ------------------------------------------------------------------------------------- */
static int may_set_parameter(const Model *M)
{
    return M->core.phase == PHASE_INSTANTIATED || M->core.phase == PHASE_INITIALIZATION;
}

Status model_get_real(Model *M, unsigned vr, double *value)
{
    const Variable *var = find(REALS, N_REALS, vr);
    if (var) { *value = *REAL_SLOT(&M->p, var); return STATUS_OK; }
    if (vr == VR_TIME) { *value = M->core.time; return STATUS_OK; }
    if (vr < VR_A_CASING || vr > VR_THETA_SHAFT) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "get: no Float64 variable has value reference %u", vr);
        return STATUS_ERROR;
    }
    if (!M->prepared && model_prepare(M) != STATUS_OK) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "get: value reference %u cannot be computed with these parameters", vr);
        return STATUS_ERROR;
    }
    if (!M->cache_ok || M->cache_time != M->core.time) {
        model_outputs(M, M->core.time, &M->cache);
        M->cache_time = M->core.time;
        M->cache_ok = 1;
    }
    switch (vr) {
    case VR_A_CASING: *value = M->cache.a_casing; break;
    case VR_A_1X: *value = M->cache.a_1x; break;
    case VR_A_2X: *value = M->cache.a_2x; break;
    case VR_A_NOISE: *value = M->cache.a_noise; break;
    case VR_F_SHAFT: *value = M->cache.f_shaft; break;
    default: *value = M->cache.theta_shaft; break;
    }
    return STATUS_OK;
}

Status model_set_real(Model *M, unsigned vr, double value)
{
    const Variable *var = find(REALS, N_REALS, vr);
    if (!var) {
        if (vr <= VR_MAX && !find(INTS, N_INTS, vr))
            model_log(M, STATUS_ERROR, LOG_ERROR,
                      "set: the variable with value reference %u is not a parameter and cannot be set", vr);
        else
            model_log(M, STATUS_ERROR, LOG_ERROR, "set: no Float64 variable has value reference %u", vr);
        return STATUS_ERROR;
    }
    if (fmu_check_value(M, var->name, value, var->min, var->max) != STATUS_OK) return STATUS_ERROR;
    if (!may_set_parameter(M)) {
        model_log(M, STATUS_ERROR, LOG_ERROR,
                  "set: %s = %.9g refused: %s is a fixed parameter; it may be set only before initialization ends",
                  var->name, value, var->name);
        return STATUS_ERROR;
    }
    *REAL_SLOT(&M->p, var) = value;
    M->prepared = 0;
    M->cache_ok = 0;
    return STATUS_OK;
}

Status model_get_int(Model *M, unsigned vr, int *value)
{
    const Variable *var = find(INTS, N_INTS, vr);
    if (!var) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "get: no integer variable has value reference %u", vr);
        return STATUS_ERROR;
    }
    *value = *INT_SLOT(&M->p, var);
    return STATUS_OK;
}

Status model_set_int(Model *M, unsigned vr, int value)
{
    const Variable *var = find(INTS, N_INTS, vr);
    if (!var) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "set: no integer variable has value reference %u", vr);
        return STATUS_ERROR;
    }
    if (value < var->min || value > var->max) {
        model_log(M, STATUS_ERROR, LOG_ERROR, "set: %s = %d is outside its range [%.0f, %.0f]",
                  var->name, value, var->min, var->max);
        return STATUS_ERROR;
    }
    if (!may_set_parameter(M)) {
        model_log(M, STATUS_ERROR, LOG_ERROR,
                  "set: %s = %d refused: %s is a fixed parameter; it may be set only before initialization ends",
                  var->name, value, var->name);
        return STATUS_ERROR;
    }
    *INT_SLOT(&M->p, var) = value;
    M->prepared = 0;
    M->cache_ok = 0;
    return STATUS_OK;
}

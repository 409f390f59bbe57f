/*
 * A C harness that loads the ClampPipe FMI 2 binary and times it without Python:
 *   fmu_harness SO GUID steps N H      N x (doStep(H) + getReal(x))   -> seconds
 *   fmu_harness SO GUID sweep T TOL [m k c b F_c v_eps [H]]
 *                                      one doStep over a T-second base sweep (1 g, 110 Hz up at 1 Hz/s),
 *                                      or doSteps of H s (+ getReal(x)) if H is given -> seconds
 *   fmu_harness SO GUID ends T TOL K m k c b F_c v_eps
 *                                      for t_j = j T / K (j = 1..K), a fresh instance that goes from 0
 *                                      to t_j in one doStep; prints x(t_j), one a line. A one-doStep
 *                                      run takes the same integrator steps as the T-second one up to its
 *                                      last, which it shortens to end on t_j: so these are samples of
 *                                      the long doStep's own trajectory, whose error can be measured.
 */
#define _POSIX_C_SOURCE 199309L
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "fmi2Functions.h"

static void logger(fmi2ComponentEnvironment e, fmi2String n, fmi2Status s, fmi2String c, fmi2String m, ...)
{
    (void)e; (void)n; (void)c;
    if (s > fmi2OK) fprintf(stderr, "[%d] %s\n", (int)s, m);
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

typedef struct {
    fmi2InstantiateTYPE *instantiate;
    fmi2SetupExperimentTYPE *setup;
    fmi2EnterInitializationModeTYPE *enter;
    fmi2ExitInitializationModeTYPE *exit_init;
    fmi2DoStepTYPE *do_step;
    fmi2GetRealTYPE *get_real;
    fmi2SetRealTYPE *set_real;
    fmi2SetIntegerTYPE *set_integer;
    fmi2FreeInstanceTYPE *free_instance;
} Api;

static const fmi2ValueReference VR_X = 30;
static fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};

/* An initialised instance on the 1 g up-sweep 110 -> 150 Hz at 1 Hz/s, with the clamp's
   m k c b F_c v_eps if clamp is given; NULL if instantiation fails. */
static fmi2Component sweep_instance(const Api *f, const char *guid, double tol, const double *clamp)
{
    fmi2ValueReference vr_exc = 8, vr_p[5] = {11, 12, 13, 14, 15}, vr_c[6] = {1, 2, 3, 4, 16, 17};
    fmi2Real p[5] = {1.0, 110.0, 150.0, 1.0, 9.8};
    fmi2Integer exc = 4;
    fmi2Component c = f->instantiate("bench", fmi2CoSimulation, guid, "", &callbacks, fmi2False, fmi2False);
    if (!c) return NULL;
    f->setup(c, fmi2True, tol, 0.0, fmi2False, 0.0);
    f->set_integer(c, &vr_exc, 1, &exc);
    f->set_real(c, vr_p, 5, p);
    if (clamp) f->set_real(c, vr_c, 6, clamp);
    f->enter(c);
    f->exit_init(c);
    return c;
}

#define LOAD(field, name) \
    if (!(api.field = (name##TYPE *)dlsym(lib, #name))) { fprintf(stderr, "no %s\n", #name); return 2; }

int main(int argc, char **argv)
{
    void *lib;
    Api api;
    fmi2Component c;
    double t0, value, clamp[6];
    long i, n;
    int j, have_clamp;
    if (argc < 6) {
        fprintf(stderr, "usage: %s SO GUID steps N H | sweep T TOL [clamp [H]] | ends T TOL K clamp\n", argv[0]);
        return 2;
    }
    lib = dlopen(argv[1], RTLD_NOW);
    if (!lib) { fprintf(stderr, "%s\n", dlerror()); return 2; }
    LOAD(instantiate, fmi2Instantiate) LOAD(setup, fmi2SetupExperiment)
    LOAD(enter, fmi2EnterInitializationMode) LOAD(exit_init, fmi2ExitInitializationMode)
    LOAD(do_step, fmi2DoStep) LOAD(get_real, fmi2GetReal) LOAD(set_real, fmi2SetReal)
    LOAD(set_integer, fmi2SetInteger) LOAD(free_instance, fmi2FreeInstance)

    if (strcmp(argv[3], "steps") == 0) {
        double h = atof(argv[5]), t = 0.0;
        n = atol(argv[4]);
        c = api.instantiate("bench", fmi2CoSimulation, argv[2], "", &callbacks, fmi2False, fmi2False);
        if (!c) return 2;
        api.setup(c, fmi2False, 0.0, 0.0, fmi2False, 0.0);
        api.enter(c);
        api.exit_init(c);
        t0 = now();
        for (i = 0; i < n; i++) {
            if (api.do_step(c, t, h, fmi2True) != fmi2OK) return 3;
            t += h;
            api.get_real(c, &VR_X, 1, &value);
        }
        printf("%.9f\n", now() - t0);
        api.free_instance(c);
        return 0;
    }

    if (strcmp(argv[3], "ends") == 0) {
        double T = atof(argv[4]), tol = atof(argv[5]);
        long k = argc >= 7 ? atol(argv[6]) : 0;
        if (argc < 13 || k < 1) { fprintf(stderr, "ends needs T TOL K m k c b F_c v_eps\n"); return 2; }
        for (j = 0; j < 6; j++) clamp[j] = atof(argv[7 + j]);
        for (i = 1; i <= k; i++) {
            double t_end = T * (double)i / (double)k;
            c = sweep_instance(&api, argv[2], tol, clamp);
            if (!c) return 2;
            if (api.do_step(c, 0.0, t_end, fmi2True) != fmi2OK) return 3;
            api.get_real(c, &VR_X, 1, &value);
            printf("%.17e\n", value);
            api.free_instance(c);
        }
        return 0;
    }

    {   /* sweep */
        double T = atof(argv[4]), tol = atof(argv[5]);
        have_clamp = argc >= 12;
        if (have_clamp) for (j = 0; j < 6; j++) clamp[j] = atof(argv[6 + j]);
        c = sweep_instance(&api, argv[2], tol, have_clamp ? clamp : NULL);
        if (!c) return 2;
        if (argc >= 13) {   /* communication steps of H, as a sampled run makes them */
            double h = atof(argv[12]);
            n = (long)(T / h + 0.5);
            t0 = now();
            for (i = 0; i < n; i++) {
                if (api.do_step(c, i * h, h, fmi2True) != fmi2OK) return 3;
                api.get_real(c, &VR_X, 1, &value);
            }
        } else {
            t0 = now();
            if (api.do_step(c, 0.0, T, fmi2True) != fmi2OK) return 3;
        }
        printf("%.9f\n", now() - t0);
        api.get_real(c, &VR_X, 1, &value);
        fprintf(stderr, "x(T) = %.9e\n", value);
        api.free_instance(c);
    }
    return 0;
}

/*
 * A C harness that loads the ClampPipe FMI 2 binary and times it without Python:
 *   fmu_harness SO GUID steps N H      N x (doStep(H) + getReal(x))   -> seconds
 *   fmu_harness SO GUID sweep T TOL [m k c b F_c v_eps [H]]
 *                                      one doStep over a T-second base sweep (1 g, 110 Hz up at 1 Hz/s),
 *                                      or doSteps of H s (+ getReal(x)) if H is given
 * Prints the wall time of the timed part in seconds.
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

#define LOAD(name) name##TYPE *name = (name##TYPE *)dlsym(lib, #name); if (!name) { fprintf(stderr, "no %s\n", #name); return 2; }

int main(int argc, char **argv)
{
    void *lib;
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2Component c;
    double t0, t = 0.0, value;
    fmi2ValueReference vr_x = 30, vr_p[6] = {8, 11, 12, 13, 14, 15};
    fmi2Real p[6];
    fmi2Integer exc = 4;
    fmi2ValueReference vr_exc = 8;
    long i, n;
    if (argc < 6) { fprintf(stderr, "usage: %s SO GUID steps N H | sweep T TOL\n", argv[0]); return 2; }
    lib = dlopen(argv[1], RTLD_NOW);
    if (!lib) { fprintf(stderr, "%s\n", dlerror()); return 2; }
    {
        LOAD(fmi2Instantiate) LOAD(fmi2SetupExperiment) LOAD(fmi2EnterInitializationMode)
        LOAD(fmi2ExitInitializationMode) LOAD(fmi2DoStep) LOAD(fmi2GetReal) LOAD(fmi2SetReal)
        LOAD(fmi2SetInteger) LOAD(fmi2FreeInstance)
        c = fmi2Instantiate("bench", fmi2CoSimulation, argv[2], "", &cb, fmi2False, fmi2False);
        if (!c) return 2;
        if (strcmp(argv[3], "steps") == 0) {
            double h = atof(argv[5]);
            n = atol(argv[4]);
            fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0);
            fmi2EnterInitializationMode(c);
            fmi2ExitInitializationMode(c);
            t0 = now();
            for (i = 0; i < n; i++) {
                if (fmi2DoStep(c, t, h, fmi2True) != fmi2OK) return 3;
                t += h;
                fmi2GetReal(c, &vr_x, 1, &value);
            }
            printf("%.9f\n", now() - t0);
        } else {
            double T = atof(argv[4]), tol = atof(argv[5]);
            fmi2SetupExperiment(c, fmi2True, tol, 0.0, fmi2False, 0.0);
            fmi2SetInteger(c, &vr_exc, 1, &exc);
            p[0] = 1.0; p[1] = 110.0; p[2] = 150.0; p[3] = 1.0; p[4] = 9.8;
            fmi2SetReal(c, vr_p + 1, 5, p);
            if (argc >= 12) {   /* an explicit cubic clamp with friction */
                fmi2ValueReference vr_c[6] = {1, 2, 3, 4, 16, 17};
                fmi2Real pc[6];
                int j;
                for (j = 0; j < 6; j++) pc[j] = atof(argv[6 + j]);
                fmi2SetReal(c, vr_c, 6, pc);
            }
            fmi2EnterInitializationMode(c);
            fmi2ExitInitializationMode(c);
            if (argc >= 13) {   /* communication steps of H, as a sampled run makes them */
                double h = atof(argv[12]);
                n = (long)(T / h + 0.5);
                t0 = now();
                for (i = 0; i < n; i++) {
                    if (fmi2DoStep(c, i * h, h, fmi2True) != fmi2OK) return 3;
                    fmi2GetReal(c, &vr_x, 1, &value);
                }
            } else {
                t0 = now();
                if (fmi2DoStep(c, 0.0, T, fmi2True) != fmi2OK) return 3;
            }
            printf("%.9f\n", now() - t0);
            fmi2GetReal(c, &vr_x, 1, &value);
            fprintf(stderr, "x(T) = %.9e\n", value);
        }
        fmi2FreeInstance(c);
    }
    return 0;
}

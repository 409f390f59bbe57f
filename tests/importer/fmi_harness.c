/*
 * An independent FMI importer for the tests: loads an FMU's binary with dlopen and runs it,
 * FMI 2 or FMI 3, Co-Simulation or Model Exchange, as an integrator that is not fmpy would.
 *
 *   fmi_harness BINARY 2|3 cs|me TOKEN [options]
 *     --stop T --step H          stop time (s), output / communication interval (s)
 *     --start T0                 start time (s), also the time a restored state resumes from;
 *                                the output grid is i H (i integer) whatever T0
 *     --tol TOL                  relative tolerance passed to the FMU (none if not given)
 *     --real VR=V --int VR=V     start values, set before initialization
 *     --out VR --bool VR         outputs recorded after every interval (Float64 / Boolean)
 *     --nx N --nz N              Model Exchange: numbers of states and event indicators
 *     --me-step H                Model Exchange: fixed RK4 step (s), default H / 10
 *     --completed                Model Exchange: call completedIntegratorStep after every step
 *     --log                      instantiate with loggingOn (every category)
 *     --save-at T FILE           serialize the FMU state at the first output time >= T into FILE
 *     --restore FILE             deserialize FILE and set it ...
 *     --restore-when instantiated|initialized   ... right after instantiation (no initialization
 *                                follows) or after exitInitializationMode (default)
 *     --no-event-after-restore   Model Exchange: integrate on in the restored mode without an event
 *                                iteration first (as Reference-FMUs fmusim does with
 *                                --initial-fmu-state-file): no next event time is known until the
 *                                FMU asks for event mode from completedIntegratorStep
 *     --ignore-time-events       Model Exchange: never stop at the announced next event time (an
 *                                importer that steps past time events)
 *
 * Model Exchange: classical RK4 at a fixed step, cut at time events; a sign change of an event
 * indicator over a step is located by bisection on the step length (real RK4 steps) and the FMU
 * is taken to the right end of the bracket. The harness trusts the FMU's flags: the states are
 * read back after an event only when valuesOfContinuousStatesChanged says so.
 *
 * Output on stdout, one record a line:
 *   ROW t v...                 the outputs (%.17g; Booleans as 0/1)
 *   EVENT t kind changed       kind: indicator K (the index that crossed), time, step
 *   LOG status category text   every message the FMU logs
 *   END status t               status: ok, discard, error, terminated; t the last time reached
 */
#define _POSIX_C_SOURCE 200809L
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"
#include "fmi3Functions.h"

#define MAX_VARS 64
#define MAX_X 32

typedef struct {
    int version, cs, completed, log;
    const char *binary, *token, *save_file, *restore_file;
    int restore_after_init, no_event_after_restore, ignore_time_events;
    double t0, stop, step, me_step, tol, save_at;
    int tol_defined;
    unsigned rvr[MAX_VARS], ivr[MAX_VARS], out[MAX_VARS], bout[MAX_VARS];
    double rval[MAX_VARS];
    long long ival[MAX_VARS];
    int nr, ni, nout, nbout, nx, nz;
} Options;

static Options O;
static void *lib;
static void *inst;   /* fmi2Component or fmi3Instance */

static void die(const char *fmt, ...)
{
    va_list a;
    va_start(a, fmt);
    fprintf(stderr, "fmi_harness: ");
    vfprintf(stderr, fmt, a);
    fprintf(stderr, "\n");
    va_end(a);
    exit(2);
}

static void *sym(const char *name)
{
    void *p = dlsym(lib, name);
    if (!p) die("%s not exported by %s", name, O.binary);
    return p;
}
#define F(name) ((name##TYPE *)sym(#name))

/* ---- logging ---- */
static const char *status_name(int s)
{
    static const char *n[] = {"ok", "warning", "discard", "error", "fatal", "pending"};
    return s >= 0 && s <= 5 ? n[s] : "?";
}

static void logger2(fmi2ComponentEnvironment e, fmi2String name, fmi2Status s, fmi2String cat, fmi2String msg, ...)
{
    (void)e; (void)name;
    printf("LOG %s %s %s\n", status_name((int)s), cat ? cat : "-", msg ? msg : "");
}

static void logger3(fmi3InstanceEnvironment e, fmi3Status s, fmi3String cat, fmi3String msg)
{
    (void)e;
    printf("LOG %s %s %s\n", status_name((int)s), cat ? cat : "-", msg ? msg : "");
}

static fmi2CallbackFunctions cb2 = {logger2, calloc, free, NULL, NULL};

/* ---- the calls both versions have, as one set of wrappers: status as int (0 OK .. 4 Fatal) ---- */
static int check(int status, const char *fn)
{
    if (status > 1) printf("LOG call %s returned %s\n", fn, status_name(status));
    return status;
}

static void instantiate(void)
{
    if (O.version == 2) {
        inst = F(fmi2Instantiate)("harness", O.cs ? fmi2CoSimulation : fmi2ModelExchange, O.token, "", &cb2,
                                  fmi2False, O.log ? fmi2True : fmi2False);
    } else if (O.cs) {
        inst = F(fmi3InstantiateCoSimulation)("harness", O.token, NULL, fmi3False, O.log != 0, fmi3False, fmi3False,
                                              NULL, 0, NULL, logger3, NULL);
    } else {
        inst = F(fmi3InstantiateModelExchange)("harness", O.token, NULL, fmi3False, O.log != 0, NULL, logger3);
    }
    if (!inst) die("instantiation failed");
}

static int set_start_values(void)
{
    int i, s = 0;
    for (i = 0; i < O.nr && s <= 1; i++) {
        fmi2ValueReference vr = O.rvr[i];
        if (O.version == 2) s = check(F(fmi2SetReal)(inst, &vr, 1, &O.rval[i]), "setReal");
        else s = check(F(fmi3SetFloat64)(inst, &vr, 1, &O.rval[i], 1), "setFloat64");
    }
    for (i = 0; i < O.ni && s <= 1; i++) {
        fmi2ValueReference vr = O.ivr[i];
        if (O.version == 2) {
            fmi2Integer v = (fmi2Integer)O.ival[i];
            s = check(F(fmi2SetInteger)(inst, &vr, 1, &v), "setInteger");
        } else {
            fmi3Int64 v = O.ival[i];
            s = check(F(fmi3SetInt64)(inst, &vr, 1, &v, 1), "setInt64");
        }
    }
    return s;
}

static int initialize(void)
{
    int s;
    if (O.version == 2) {
        s = check(F(fmi2SetupExperiment)(inst, O.tol_defined, O.tol, O.t0, fmi2False, 0.0), "setupExperiment");
        if (s <= 1) s = set_start_values();
        if (s <= 1) s = check(F(fmi2EnterInitializationMode)(inst), "enterInitializationMode");
        if (s <= 1) s = check(F(fmi2ExitInitializationMode)(inst), "exitInitializationMode");
    } else {
        s = set_start_values();
        if (s <= 1) s = check(F(fmi3EnterInitializationMode)(inst, O.tol_defined, O.tol, O.t0, fmi3False, 0.0),
                              "enterInitializationMode");
        if (s <= 1) s = check(F(fmi3ExitInitializationMode)(inst), "exitInitializationMode");
    }
    return s;
}

static void print_row(double t)
{
    int i;
    double r[MAX_VARS];
    printf("ROW %.17g", t);
    if (O.nout) {
        if (O.version == 2) check(F(fmi2GetReal)(inst, O.out, O.nout, r), "getReal");
        else check(F(fmi3GetFloat64)(inst, O.out, O.nout, r, O.nout), "getFloat64");
        for (i = 0; i < O.nout; i++) printf(" %.17g", r[i]);
    }
    for (i = 0; i < O.nbout; i++) {
        int b;
        if (O.version == 2) {
            fmi2Boolean v = 0;
            check(F(fmi2GetBoolean)(inst, &O.bout[i], 1, &v), "getBoolean");
            b = v != 0;
        } else {
            fmi3Boolean v = 0;
            check(F(fmi3GetBoolean)(inst, &O.bout[i], 1, &v, 1), "getBoolean");
            b = v != 0;
        }
        printf(" %d", b);
    }
    printf("\n");
}

static void save_state(const char *file)
{
    size_t size = 0;
    unsigned char *buf;
    FILE *f;
    int s;
    if (O.version == 2) {
        fmi2FMUstate st = NULL;
        s = check(F(fmi2GetFMUstate)(inst, &st), "getFMUstate");
        if (s <= 1) s = check(F(fmi2SerializedFMUstateSize)(inst, st, &size), "serializedFMUstateSize");
        buf = (unsigned char *)malloc(size ? size : 1);
        if (s <= 1) s = check(F(fmi2SerializeFMUstate)(inst, st, (fmi2Byte *)buf, size), "serializeFMUstate");
        F(fmi2FreeFMUstate)(inst, &st);
    } else {
        fmi3FMUState st = NULL;
        s = check(F(fmi3GetFMUState)(inst, &st), "getFMUState");
        if (s <= 1) s = check(F(fmi3SerializedFMUStateSize)(inst, st, &size), "serializedFMUStateSize");
        buf = (unsigned char *)malloc(size ? size : 1);
        if (s <= 1) s = check(F(fmi3SerializeFMUState)(inst, st, buf, size), "serializeFMUState");
        F(fmi3FreeFMUState)(inst, &st);
    }
    if (s > 1) die("could not serialize the state");
    f = fopen(file, "wb");
    if (!f || fwrite(buf, 1, size, f) != size) die("cannot write %s", file);
    fclose(f);
    free(buf);
}

static int restore_state(const char *file)
{
    FILE *f = fopen(file, "rb");
    unsigned char *buf;
    long size;
    int s;
    if (!f) die("cannot read %s", file);
    fseek(f, 0, SEEK_END);
    size = ftell(f);
    fseek(f, 0, SEEK_SET);
    buf = (unsigned char *)malloc(size > 0 ? (size_t)size : 1);
    if (fread(buf, 1, (size_t)size, f) != (size_t)size) die("cannot read %s", file);
    fclose(f);
    if (O.version == 2) {
        fmi2FMUstate st = NULL;
        s = check(F(fmi2DeSerializeFMUstate)(inst, (const fmi2Byte *)buf, (size_t)size, &st), "deSerializeFMUstate");
        if (s <= 1) s = check(F(fmi2SetFMUstate)(inst, st), "setFMUstate");
        if (st) F(fmi2FreeFMUstate)(inst, &st);
    } else {
        fmi3FMUState st = NULL;
        s = check(F(fmi3DeserializeFMUState)(inst, buf, (size_t)size, &st), "deserializeFMUState");
        if (s <= 1) s = check(F(fmi3SetFMUState)(inst, st), "setFMUState");
        if (st) F(fmi3FreeFMUState)(inst, &st);
    }
    free(buf);
    return s;
}

static void finish(const char *status, double t)
{
    printf("END %s %.17g\n", status, t);
    fflush(stdout);
    if (O.version == 2) F(fmi2FreeInstance)(inst);
    else F(fmi3FreeInstance)(inst);
    exit(0);
}

/* ---- Co-Simulation: fixed communication steps ---- */
static void run_cs(void)
{
    double t = O.t0;
    long i, i0 = (long)floor(O.t0 / O.step + 0.5), n = (long)floor(O.stop / O.step + 0.5);
    int saved = 0;
    print_row(t);
    for (i = i0 + 1; i <= n; i++) {
        double t_next = i == n ? O.stop : i * O.step;   /* the grid i H, whatever the start */
        int s, terminate = 0;
        if (O.version == 2) {
            fmi2Boolean b = fmi2False;
            s = check(F(fmi2DoStep)(inst, t, t_next - t, fmi2True), "doStep");
            if (s == fmi2Discard && F(fmi2GetBooleanStatus)(inst, fmi2Terminated, &b) == fmi2OK) terminate = b;
        } else {
            fmi3Boolean ev = 0, term = 0, early = 0;
            fmi3Float64 last = t;
            s = check(F(fmi3DoStep)(inst, t, t_next - t, fmi3True, &ev, &term, &early, &last), "doStep");
            terminate = term;
        }
        if (s >= 3) finish("error", t);
        if (s == 2) { print_row(t_next); finish(terminate ? "terminated" : "discard", t); }
        t = t_next;
        print_row(t);
        if (O.save_file && !saved && t >= O.save_at - 1e-12) { save_state(O.save_file); saved = 1; }
        if (terminate) finish("terminated", t);
    }
    finish("ok", t);
}

/* ---- Model Exchange: fixed-step RK4 with event location ---- */
static double x[MAX_X], z_old[MAX_X];

static int me_set(double t, const double *xs)
{
    int s;
    if (O.version == 2) {
        s = F(fmi2SetTime)(inst, t);
        if (s <= 1 && O.nx) s = F(fmi2SetContinuousStates)(inst, xs, O.nx);
    } else {
        s = F(fmi3SetTime)(inst, t);
        if (s <= 1 && O.nx) s = F(fmi3SetContinuousStates)(inst, xs, O.nx);
    }
    return check(s, "setTime/setContinuousStates");
}

static int me_der(double t, const double *xs, double *dx)
{
    int s = me_set(t, xs);
    if (s > 1) return s;
    if (!O.nx) return 0;
    if (O.version == 2) return check(F(fmi2GetDerivatives)(inst, dx, O.nx), "getDerivatives");
    return check(F(fmi3GetContinuousStateDerivatives)(inst, dx, O.nx), "getContinuousStateDerivatives");
}

static int me_indicators(double *z)
{
    if (!O.nz) return 0;
    if (O.version == 2) return check(F(fmi2GetEventIndicators)(inst, z, O.nz), "getEventIndicators");
    return check(F(fmi3GetEventIndicators)(inst, z, O.nz), "getEventIndicators");
}

static int me_get_states(double *xs)
{
    if (!O.nx) return 0;
    if (O.version == 2) return check(F(fmi2GetContinuousStates)(inst, xs, O.nx), "getContinuousStates");
    return check(F(fmi3GetContinuousStates)(inst, xs, O.nx), "getContinuousStates");
}

/* One RK4 step of size h from (t, x0) into x1. */
static int rk4(double t, const double *x0, double h, double *x1)
{
    double k1[MAX_X], k2[MAX_X], k3[MAX_X], k4[MAX_X], y[MAX_X];
    int i, s;
    if ((s = me_der(t, x0, k1)) > 1) return s;
    for (i = 0; i < O.nx; i++) y[i] = x0[i] + 0.5 * h * k1[i];
    if ((s = me_der(t + 0.5 * h, y, k2)) > 1) return s;
    for (i = 0; i < O.nx; i++) y[i] = x0[i] + 0.5 * h * k2[i];
    if ((s = me_der(t + 0.5 * h, y, k3)) > 1) return s;
    for (i = 0; i < O.nx; i++) y[i] = x0[i] + h * k3[i];
    if ((s = me_der(t + h, y, k4)) > 1) return s;
    for (i = 0; i < O.nx; i++) x1[i] = x0[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    return 0;
}

/* Event mode until the FMU needs no further iteration; returns 1 on terminateSimulation. */
static int event_iteration(double t, const char *kind, int index, int *next_defined, double *next_time)
{
    int need = 1, terminate = 0, changed = 0, s;
    while (need) {
        if (O.version == 2) {
            fmi2EventInfo e;
            memset(&e, 0, sizeof(e));
            s = check(F(fmi2NewDiscreteStates)(inst, &e), "newDiscreteStates");
            need = e.newDiscreteStatesNeeded;
            terminate = e.terminateSimulation;
            changed |= e.valuesOfContinuousStatesChanged;
            *next_defined = e.nextEventTimeDefined;
            *next_time = e.nextEventTime;
        } else {
            fmi3Boolean nu = 0, te = 0, nc = 0, vc = 0, nd = 0;
            fmi3Float64 nt = 0.0;
            s = check(F(fmi3UpdateDiscreteStates)(inst, &nu, &te, &nc, &vc, &nd, &nt), "updateDiscreteStates");
            need = nu; terminate = te; changed |= vc; *next_defined = nd; *next_time = nt;
        }
        if (s > 1) { print_row(t); finish(s == 2 ? "discard" : "error", t); }
        if (terminate) break;
    }
    if (index >= 0) printf("EVENT %.17g %s %d %d\n", t, kind, index, changed);
    else printf("EVENT %.17g %s - %d\n", t, kind, changed);
    if (changed) me_get_states(x);   /* only when told */
    return terminate;
}

static int enter_event_mode(void)
{
    if (O.version == 2) return check(F(fmi2EnterEventMode)(inst), "enterEventMode");
    return check(F(fmi3EnterEventMode)(inst), "enterEventMode");
}

static int enter_continuous(void)
{
    if (O.version == 2) return check(F(fmi2EnterContinuousTimeMode)(inst), "enterContinuousTimeMode");
    return check(F(fmi3EnterContinuousTimeMode)(inst), "enterContinuousTimeMode");
}

static int crossed(const double *a, const double *b)
{
    int i;
    for (i = 0; i < O.nz; i++)
        if ((a[i] > 0.0) != (b[i] > 0.0)) return i;
    return -1;
}

static void run_me(int first_event_iteration, int event_iteration_first)
{
    double t = O.t0, next_time = 0.0, t_out, x1[MAX_X], z1[MAX_X];
    int next_defined = 0, saved = 0, k;
    long i_out = (long)floor(O.t0 / O.step + 0.5) + 1, n_out = (long)floor(O.stop / O.step + 0.5);
    if (O.nx > MAX_X || O.nz > MAX_X) die("too many states or indicators");
    if (event_iteration_first) {
        if (first_event_iteration) {
            if (enter_event_mode() > 1) finish("error", t);
        }
        if (event_iteration(t, "step", -1, &next_defined, &next_time)) finish("terminated", t);
        if (enter_continuous() > 1) finish("error", t);
    }
    me_get_states(x);
    me_set(t, x);
    me_indicators(z_old);
    print_row(t);
    t_out = i_out >= n_out ? O.stop : i_out * O.step;
    while (t < O.stop - 1e-13 * fmax(1.0, fabs(O.stop))) {
        double t_end = fmin(t + O.me_step, t_out), h;
        int time_event = 0, index, enter = 0, terminate = 0, s;
        if (O.ignore_time_events) next_defined = 0;
        if (next_defined && next_time <= t_end + 1e-13 * fmax(1.0, fabs(t))) { t_end = next_time; time_event = 1; }
        h = t_end - t;
        if (h > 0.0) {
            if (rk4(t, x, h, x1) > 1) finish("error", t);
            me_set(t_end, x1);
            me_indicators(z1);
            index = crossed(z_old, z1);
            if (index >= 0) {   /* bisection on the step length, with real RK4 steps */
                double lo = 0.0, hi = h;
                for (k = 0; k < 200 && hi - lo > 1e-13 * fmax(1.0, fabs(t)); k++) {
                    double mid = 0.5 * (lo + hi), xm[MAX_X], zm[MAX_X];
                    rk4(t, x, mid, xm);
                    me_set(t + mid, xm);
                    me_indicators(zm);
                    if (crossed(z_old, zm) >= 0) { hi = mid; memcpy(x1, xm, sizeof(xm)); memcpy(z1, zm, sizeof(zm)); }
                    else lo = mid;
                }
                rk4(t, x, hi, x1);
                t_end = t + hi;
                me_set(t_end, x1);
                me_indicators(z1);
                index = crossed(z_old, z1);
                time_event = 0;
            }
            memcpy(x, x1, sizeof(double) * (size_t)O.nx);
            t = t_end;
            if (O.completed) {
                if (O.version == 2) {
                    fmi2Boolean e = 0, te = 0;
                    s = check(F(fmi2CompletedIntegratorStep)(inst, fmi2True, &e, &te), "completedIntegratorStep");
                    enter = e; terminate = te;
                } else {
                    fmi3Boolean e = 0, te = 0;
                    s = check(F(fmi3CompletedIntegratorStep)(inst, fmi3True, &e, &te), "completedIntegratorStep");
                    enter = e; terminate = te;
                }
                if (s > 1 || terminate) {   /* the outputs where it stopped */
                    print_row(t);
                    finish(s == 3 ? "error" : (terminate ? "terminated" : "discard"), t);
                }
            }
            if (index >= 0 || time_event || enter) {
                if (enter_event_mode() > 1) finish("error", t);
                if (event_iteration(t, index >= 0 ? "indicator" : time_event ? "time" : "step", index,
                                    &next_defined, &next_time)) {
                    print_row(t);
                    finish("terminated", t);
                }
                if (enter_continuous() > 1) finish("error", t);
                me_set(t, x);
                me_indicators(z1);
            }
            memcpy(z_old, z1, sizeof(double) * (size_t)O.nz);
        } else if (time_event) {
            if (enter_event_mode() > 1) finish("error", t);
            if (event_iteration(t, "time", -1, &next_defined, &next_time)) finish("terminated", t);
            if (enter_continuous() > 1) finish("error", t);
            me_set(t, x);
            me_indicators(z_old);
        }
        if (t >= t_out - 1e-13 * fmax(1.0, fabs(t_out))) {
            print_row(t);
            if (O.save_file && !saved && t >= O.save_at - 1e-12) { save_state(O.save_file); saved = 1; }
            i_out++;
            t_out = i_out >= n_out ? O.stop : i_out * O.step;
        }
    }
    finish("ok", t);
}

static void parse_pair(const char *arg, unsigned *vr, const char **value)
{
    const char *eq = strchr(arg, '=');
    if (!eq) die("expected VR=VALUE, got %s", arg);
    *vr = (unsigned)strtoul(arg, NULL, 10);
    *value = eq + 1;
}

int main(int argc, char **argv)
{
    int i, s;
    if (argc < 5) die("usage: fmi_harness BINARY 2|3 cs|me TOKEN [options]");
    O.binary = argv[1];
    O.version = atoi(argv[2]);
    O.cs = strcmp(argv[3], "cs") == 0;
    O.token = argv[4];
    O.stop = 1.0; O.step = 1e-3; O.restore_after_init = 1;
    for (i = 5; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        unsigned vr;
        const char *val;
        int flag = !strcmp(a, "--completed") || !strcmp(a, "--log") || !strcmp(a, "--no-event-after-restore") ||
                   !strcmp(a, "--ignore-time-events");
        if (!v && !flag) die("%s needs a value", a);
        if (!strcmp(a, "--stop")) { O.stop = atof(v); i++; }
        else if (!strcmp(a, "--start")) { O.t0 = atof(v); i++; }
        else if (!strcmp(a, "--step")) { O.step = atof(v); i++; }
        else if (!strcmp(a, "--me-step")) { O.me_step = atof(v); i++; }
        else if (!strcmp(a, "--tol")) { O.tol = atof(v); O.tol_defined = 1; i++; }
        else if (!strcmp(a, "--nx")) { O.nx = atoi(v); i++; }
        else if (!strcmp(a, "--nz")) { O.nz = atoi(v); i++; }
        else if (!strcmp(a, "--completed")) { O.completed = 1; }
        else if (!strcmp(a, "--log")) { O.log = 1; }
        else if (!strcmp(a, "--no-event-after-restore")) { O.no_event_after_restore = 1; }
        else if (!strcmp(a, "--ignore-time-events")) { O.ignore_time_events = 1; }
        else if (!strcmp(a, "--real") && O.nr < MAX_VARS) {
            parse_pair(v, &vr, &val); O.rvr[O.nr] = vr; O.rval[O.nr++] = strtod(val, NULL); i++;
        } else if (!strcmp(a, "--int") && O.ni < MAX_VARS) {
            parse_pair(v, &vr, &val); O.ivr[O.ni] = vr; O.ival[O.ni++] = strtoll(val, NULL, 10); i++;
        } else if (!strcmp(a, "--out") && O.nout < MAX_VARS) { O.out[O.nout++] = (unsigned)atoi(v); i++; }
        else if (!strcmp(a, "--bool") && O.nbout < MAX_VARS) { O.bout[O.nbout++] = (unsigned)atoi(v); i++; }
        else if (!strcmp(a, "--save-at") && i + 2 < argc) { O.save_at = atof(v); O.save_file = argv[i + 2]; i += 2; }
        else if (!strcmp(a, "--restore")) { O.restore_file = v; i++; }
        else if (!strcmp(a, "--restore-when")) { O.restore_after_init = strcmp(v, "instantiated") != 0; i++; }
        else die("unknown option %s", a);
    }
    if (!(O.step > 0.0) || !(O.stop > O.t0)) die("need --step > 0 and --stop > --start");
    if (!(O.me_step > 0.0)) O.me_step = O.step / 10.0;
    lib = dlopen(O.binary, RTLD_NOW | RTLD_LOCAL);
    if (!lib) die("dlopen: %s", dlerror());
    setvbuf(stdout, NULL, _IOLBF, 0);
    instantiate();
    if (O.restore_file && !O.restore_after_init) {
        if (restore_state(O.restore_file) > 1) finish("error", O.t0);
    } else {
        s = initialize();
        if (s > 1) finish(s == 2 ? "discard" : "error", O.t0);
        if (O.restore_file && restore_state(O.restore_file) > 1) finish("error", O.t0);
    }
    if (O.cs) run_cs();
    else run_me(O.restore_file != NULL, !(O.restore_file && O.no_event_after_restore));
    return 0;
}

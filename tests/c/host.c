/* A plain C host for FMI 2.0 FMUs: loads binaries/linux64/<modelIdentifier>.so (dlopen; on
 * macOS binaries/darwin64/<modelIdentifier>.dylib) or, built with mingw for Windows,
 * binaries/win64/<modelIdentifier>.dll (LoadLibrary) from an unzipped FMU and drives it the
 * way a simulation tool does, in Co-Simulation and (when the FMU offers it) Model Exchange with
 * its own explicit Euler integrator. Run under valgrind memcheck by tests/python/test_c_host.py,
 * under wine and (built for aarch64) under qemu-user by tests/python/test_platforms.py; also
 * the per-step benchmark against the floor FMU (`bash tests/c/run.sh --bench`).
 *
 *   host FMU_DIR DEMAND_CSV [--cycles N]             check run (schedule, FMU states, cycles)
 *   host FMU_DIR DEMAND_CSV --bench [--floor FLOOR_DIR] [--hz H] [--reps R]
 *        [--loss-model exact|table|both|none]        per-step cost and initialization time
 *        [--logging off|on|calls]                   with loggingOn false / true / and the logCalls trace
 *   host FMU_DIR DEMAND_CSV --count-allocations [--steps N] [--floor FLOOR_DIR]
 *                                                    heap calls on the per-step path (must be 0)
 *   host FMU_DIR DEMAND_CSV --first-run [--set NAME=VALUE]
 *                                                    the first run of this process
 *                                                    (instantiate, initialize, every sample),
 *                                                    then a second instance and an fmi2Reset
 *                                                    one, each timed (tests/c/first_run.py)
 *   host FMU_DIR DEMAND_CSV --digest [--hz H] [--loss-model exact|table|both]
 *                                                    the whole schedule on one instance per
 *                                                    loss model: an FNV-1a 64 digest of the
 *                                                    bits of every Real output of every step,
 *                                                    and the final energies and SOC as bits
 *                                                    (to compare builds for bit-identity)
 *
 * DEMAND_CSV is `regenblend demand --schedule NAME --csv FILE` output
 * (time_s,speed_m_s,drive_force_n,brake_force_n). The check run exits non-zero on any
 * unexpected status. One step is fmi2SetReal of the 3 inputs + fmi2DoStep + fmi2GetReal of
 * every Real output. FLOOR_DIR is the floor FMU (fmu/floor: the same FMI layer over a model
 * whose outputs are its inputs), measured in the same run as the floor of the call overhead.
 *
 * Built with -DCOUNT_ALLOCATIONS -rdynamic, the host counts every heap call the FMU makes
 * inside fmi2SetReal/fmi2DoStep/fmi2GetReal (tests/c/host_common.h). The valgrind run uses
 * the plain build (memcheck must see glibc's own allocator).
 *
 * The FMI 2.0 types and the loading of the library are tests/c/fmi2.h's (shared with
 * loop.c); the schedule, the digest and the heap counting tests/c/host_common.h's (shared
 * with host3.c). FMU_DIR is an absolute path (/dir, or C:\dir on Windows). */
#define _GNU_SOURCE
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "host_common.h"

/* ------------------------------------------------------------------ one FMU */

/* An unzipped FMU (fmi2.h: its library and functions) and the variables the host uses. */
#define NO_VR FMI2_NO_VR

typedef struct {
    Fmi2Fmu base;
    size_t n_states;        /* derivative="..." attributes */
    /* NO_VR when the FMU lacks the variable (the floor FMU has inputs and outputs only). */
    fmi2ValueReference vr_speed, vr_drive, vr_brake, vr_soc, vr_battery_energy, vr_loss_model;
    fmi2ValueReference outputs[64];
    char output_names[64][128];
    size_t n_outputs;
} Fmu;

/* Loads the FMU in `dir` and reads the variables the host uses from its model description. */
static void load(Fmu *f, const char *dir) {
    memset(f, 0, sizeof *f);
    fmi2_load(&f->base, dir);
    const char *xml = f->base.xml;
    for (const char *p = strstr(xml, " derivative=\""); p; p = strstr(p + 1, " derivative=\""))
        f->n_states++;
    f->vr_speed = f->vr_drive = f->vr_brake = f->vr_soc = f->vr_battery_energy =
        f->vr_loss_model = NO_VR;
    for (const char *p = strstr(xml, "<ScalarVariable"); p; p = strstr(p + 1, "<ScalarVariable")) {
        char name[128], vr[32], causality[32] = "local";
        if (!attribute(p, "name", name, sizeof name) || !attribute(p, "valueReference", vr, sizeof vr))
            continue;
        attribute(p, "causality", causality, sizeof causality);
        fmi2ValueReference v = (fmi2ValueReference)strtoul(vr, NULL, 10);
        const char *child = strchr(p, '>') + 1;
        while (*child == ' ' || *child == '\n' || *child == '\r') child++;
        int is_real = strncmp(child, "<Real", 5) == 0;
        if (!strcmp(name, "speed")) f->vr_speed = v;
        if (!strcmp(name, "drive_demand")) f->vr_drive = v;
        if (!strcmp(name, "brake_demand")) f->vr_brake = v;
        if (!strcmp(name, "battery.soc")) f->vr_soc = v;
        if (!strcmp(name, "energy.battery")) f->vr_battery_energy = v;
        if (!strcmp(name, "loss_model")) f->vr_loss_model = v;
        if (!strcmp(causality, "output") && is_real) {
            if (f->n_outputs == sizeof f->outputs / sizeof f->outputs[0]) die("too many outputs");
            snprintf(f->output_names[f->n_outputs], sizeof f->output_names[0], "%s", name);
            f->outputs[f->n_outputs++] = v;
        }
    }
    if (f->vr_speed == NO_VR || f->vr_drive == NO_VR || f->vr_brake == NO_VR || f->n_outputs == 0)
        die("%s/modelDescription.xml lacks speed, drive_demand, brake_demand or Real outputs", dir);
}

/* ------------------------------------------------------------------ logger */

static long errors_logged;
static int expect_errors; /* errors are part of the check being run */

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    (void)env;
    char text[2048];
    va_list ap;
    va_start(ap, message);
    vsnprintf(text, sizeof text, message, ap);
    va_end(ap);
    if (status >= fmi2Error) errors_logged++;
    if (status >= fmi2Warning && !expect_errors)
        fprintf(stderr, "[%s] %s (%d): %s\n", instance, category, (int)status, text);
}

static const fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};

/* ------------------------------------------------------------------ the schedule */

/* ------------------------------------------------------------------ stepping */

#define CHECK(call, expected)                                                          \
    do {                                                                               \
        fmi2Status s_ = (call);                                                        \
        if (s_ != (expected)) die("%s:%d: %s returned %d, expected %d", __FILE__,      \
                                  __LINE__, #call, (int)s_, (int)(expected));          \
    } while (0)

/* --logging: off (loggingOn false), on (loggingOn true, as OMSimulator instantiates), or
 * calls (loggingOn true and the logCalls trace asked for): the cost of what a host's
 * logging choice turns on, measured by the benchmark. */
static enum { LOGGING_OFF, LOGGING_ON, LOGGING_CALLS } logging_mode = LOGGING_OFF;

static fmi2Component instantiate_as(const Fmu *f, const char *name, fmi2Type type) {
    fmi2Boolean on = logging_mode == LOGGING_OFF ? fmi2False : fmi2True;
    fmi2Component c = f->base.api.Instantiate(name, type, f->base.guid, f->base.resource_uri, &callbacks,
                                         fmi2False, on);
    if (!c) die("fmi2Instantiate(%s) of %s failed", name, f->base.identifier);
    if (logging_mode == LOGGING_CALLS) {
        const fmi2String calls[1] = {"logCalls"};
        CHECK(f->base.api.SetDebugLogging(c, fmi2True, 1, calls), fmi2OK);
    }
    return c;
}

static fmi2Component instantiate(const Fmu *f, const char *name) {
    return instantiate_as(f, name, fmi2CoSimulation);
}

static void initialize(const Fmu *f, fmi2Component c, double start) {
    CHECK(f->base.api.SetupExperiment(c, fmi2False, 0.0, start, fmi2False, 0.0), fmi2OK);
    CHECK(f->base.api.EnterInitializationMode(c), fmi2OK);
    CHECK(f->base.api.ExitInitializationMode(c), fmi2OK);
}

/* One step: the 3 inputs, fmi2DoStep, every Real output. */
static fmi2Status step(const Fmu *f, fmi2Component c, const Demand *d, size_t k, double h,
                       double *out) {
    const fmi2ValueReference in_vr[3] = {f->vr_speed, f->vr_drive, f->vr_brake};
    const double in[3] = {d->speed[k], d->drive[k], d->brake[k]};
    fmi2Status s = f->base.api.SetReal(c, in_vr, 3, in);
    if (s != fmi2OK) return s;
    s = f->base.api.DoStep(c, d->t[k], h, fmi2True);
    if (s != fmi2OK) return s;
    return f->base.api.GetReal(c, f->outputs, f->n_outputs, out);
}

/* Steps `from` to `to`; the outputs of each step go to `trace` (rows of n_outputs) when it
 * is not NULL, which must then hold to - from rows. */
static void run_steps(const Fmu *f, fmi2Component c, const Demand *d, size_t from, size_t to,
                      double *trace) {
    double out[64];
    for (size_t k = from; k < to; k++) {
        double *row = trace ? trace + (k - from) * f->n_outputs : out;
        CHECK(step(f, c, d, k, d->t[k + 1] - d->t[k], row), fmi2OK);
    }
}

/* The battery energy of the Co-Simulation check run, which Model Exchange must reproduce. */
static double cs_energy;

/* The whole schedule, FMU states (get/set/serialize/deserialize, across instances) and
 * instantiate/free cycles. */
static int check_run(const Fmu *f, const Demand *d, int cycles) {
    double out[64];
    size_t last = d->n - 1, mid = last / 2, len = last - mid < 100 ? last - mid : 100;
    double *a = malloc(len * f->n_outputs * sizeof(double));
    double *b = malloc(len * f->n_outputs * sizeof(double));
    if (!a || !b) die("out of memory");

    if (strcmp(f->base.api.GetVersion(), "2.0") || strcmp(f->base.api.GetTypesPlatform(), "default"))
        die("wrong version or types platform");
    fmi2Component c = instantiate(f, "host-schedule");
    initialize(f, c, d->t[0]);
    run_steps(f, c, d, 0, mid, NULL);

    /* Save, serialize, deserialize. */
    fmi2FMUstate saved = NULL, copy = NULL;
    size_t size = 0;
    CHECK(f->base.api.GetFMUstate(c, &saved), fmi2OK);
    CHECK(f->base.api.GetFMUstate(c, &saved), fmi2OK); /* overwrite in place */
    CHECK(f->base.api.SerializedFMUstateSize(c, saved, &size), fmi2OK);
    fmi2Byte *bytes = malloc(size);
    if (!bytes) die("out of memory");
    CHECK(f->base.api.SerializeFMUstate(c, saved, bytes, size), fmi2OK);
    CHECK(f->base.api.DeSerializeFMUstate(c, bytes, size, &copy), fmi2OK);
    CHECK(f->base.api.DeSerializeFMUstate(c, bytes, size, &copy), fmi2OK); /* overwrite in place */

    /* Continue, restore, continue again: the same outputs. */
    run_steps(f, c, d, mid, mid + len, a);
    CHECK(f->base.api.SetFMUstate(c, saved), fmi2OK);
    run_steps(f, c, d, mid, mid + len, b);
    if (memcmp(a, b, len * f->n_outputs * sizeof(double))) die("restored state diverges");

    /* The deserialized state in a second instance: the same outputs again. */
    fmi2Component c2 = instantiate(f, "host-second");
    CHECK(f->base.api.SetFMUstate(c2, copy), fmi2OK);
    run_steps(f, c2, d, mid, mid + len, b);
    if (memcmp(a, b, len * f->n_outputs * sizeof(double))) die("state in another instance diverges");
    CHECK(f->base.api.FreeFMUstate(c2, &copy), fmi2OK);
    if (copy) die("fmi2FreeFMUstate left the pointer set");
    f->base.api.FreeInstance(c2);

    /* Finish the schedule from the restored point. */
    CHECK(f->base.api.SetFMUstate(c, saved), fmi2OK);
    CHECK(f->base.api.FreeFMUstate(c, &saved), fmi2OK);
    run_steps(f, c, d, mid, last, NULL);
    fmi2Real status_time = 0, soc = 0, energy = 0;
    CHECK(f->base.api.GetRealStatus(c, fmi2LastSuccessfulTime, &status_time), fmi2OK);
    CHECK(f->base.api.GetReal(c, &f->vr_soc, 1, &soc), fmi2OK);
    CHECK(f->base.api.GetReal(c, &f->vr_battery_energy, 1, &energy), fmi2OK);
    if (fabs(status_time - d->t[last]) > 1e-6) die("time %g, expected %g", status_time, d->t[last]);
    printf("schedule: %zu steps, end time %g s, SOC %.6f, battery energy %.1f J (bits %016llx)\n",
           last, status_time, soc, energy, bits(energy));
    cs_energy = energy;

    /* Rejected calls and their messages (error paths allocate too). */
    expect_errors = 1;
    long before = errors_logged;
    const fmi2ValueReference bad_vr = 99999;
    const double nan_value = NAN;
    CHECK(f->base.api.GetReal(c, NULL, 3, out), fmi2Error);
    CHECK(f->base.api.SetReal(c, &bad_vr, 1, &nan_value), fmi2Error);
    CHECK(f->base.api.SetReal(c, &f->vr_speed, 1, &nan_value), fmi2Error);
    CHECK(f->base.api.ExitInitializationMode(c), fmi2Error);
    CHECK(f->base.api.DoStep(c, 0.0, -1.0, fmi2True), fmi2Error);
    CHECK(f->base.api.DeSerializeFMUstate(c, bytes, 10, &copy), fmi2Error);
    CHECK(f->base.api.GetDirectionalDerivative(c, NULL, 0, NULL, 0, NULL, NULL), fmi2Error);
    CHECK(f->base.api.DoStep(NULL, 0.0, 1.0, fmi2True), fmi2Error);
    if (errors_logged - before != 7) die("%ld error messages, expected 7", errors_logged - before);
    f->base.api.FreeInstance(NULL);
    expect_errors = 0;

    CHECK(f->base.api.Terminate(c), fmi2OK);
    CHECK(f->base.api.Reset(c), fmi2OK);
    initialize(f, c, d->t[0]);
    run_steps(f, c, d, 0, len, b);
    f->base.api.FreeInstance(c);
    free(bytes);

    /* Instantiate/free cycles, each setting inputs and taking and dropping a state; every
     * 100th also initializes and steps. */
    for (int i = 0; i < cycles; i++) {
        fmi2Component ci = instantiate(f, "host-cycle");
        const fmi2ValueReference in_vr[3] = {f->vr_speed, f->vr_drive, f->vr_brake};
        const double in[3] = {10.0, 300.0, 0.0};
        CHECK(f->base.api.SetReal(ci, in_vr, 3, in), fmi2OK);
        fmi2FMUstate s = NULL;
        CHECK(f->base.api.GetFMUstate(ci, &s), fmi2OK);
        CHECK(f->base.api.FreeFMUstate(ci, &s), fmi2OK);
        if (i % 100 == 0) {
            initialize(f, ci, 0.0);
            run_steps(f, ci, d, 0, 10, NULL);
        }
        f->base.api.FreeInstance(ci);
    }
    printf("cycles: %d instantiate/free\n", cycles);
    free(a);
    free(b);
    return 0;
}

/* Model Exchange: the whole schedule integrated by the host's explicit Euler with the inputs
 * held over each sample (what a Co-Simulation step does inside the FMU, so the energies must
 * agree bit for bit), an FMU state taken and restored in continuous-time mode, the event-mode
 * round trip, and the ME calls that must be refused. Returns the battery energy. */
static double me_run(const Fmu *f, const Demand *d) {
    enum { MAX_STATES = 16 };
    if (f->n_states == 0 || f->n_states > MAX_STATES) die("%zu states", f->n_states);
    size_t n = f->n_states, last = d->n - 1, mid = last / 2;
    double x[MAX_STATES], dx[MAX_STATES], nominal[MAX_STATES], saved_x[MAX_STATES];
    fmi2Component c = instantiate_as(f, "host-me", fmi2ModelExchange);
    CHECK(f->base.me.GetNominalsOfContinuousStates(c, nominal, n), fmi2OK);
    initialize(f, c, d->t[0]);
    fmi2EventInfo info;
    CHECK(f->base.me.NewDiscreteStates(c, &info), fmi2OK);
    if (info.newDiscreteStatesNeeded || info.terminateSimulation || info.nextEventTimeDefined)
        die("fmi2NewDiscreteStates asks for more events");
    CHECK(f->base.me.EnterContinuousTimeMode(c), fmi2OK);
    CHECK(f->base.me.GetContinuousStates(c, x, n), fmi2OK);
    CHECK(f->base.me.GetEventIndicators(c, NULL, 0), fmi2OK);
    const fmi2ValueReference in_vr[3] = {f->vr_speed, f->vr_drive, f->vr_brake};
    fmi2FMUstate state = NULL;
    for (size_t k = 0; k < last; k++) {
        if (k == mid) {
            CHECK(f->base.api.GetFMUstate(c, &state), fmi2OK);
            memcpy(saved_x, x, n * sizeof *x);
        }
        const double in[3] = {d->speed[k], d->drive[k], d->brake[k]};
        CHECK(f->base.me.SetTime(c, d->t[k]), fmi2OK);
        CHECK(f->base.api.SetReal(c, in_vr, 3, in), fmi2OK);
        CHECK(f->base.me.GetDerivatives(c, dx, n), fmi2OK);
        double h = d->t[k + 1] - d->t[k];
        for (size_t i = 0; i < n; i++) x[i] += dx[i] * h;
        CHECK(f->base.me.SetContinuousStates(c, x, n), fmi2OK);
        fmi2Boolean event = fmi2True, terminate = fmi2True;
        CHECK(f->base.me.CompletedIntegratorStep(c, fmi2True, &event, &terminate), fmi2OK);
        if (event || terminate) die("fmi2CompletedIntegratorStep asks for an event");
    }
    double energy = 0.0;
    CHECK(f->base.api.GetReal(c, &f->vr_battery_energy, 1, &energy), fmi2OK);
    /* Restore the state of mid-schedule: the states are those saved. */
    CHECK(f->base.api.SetFMUstate(c, state), fmi2OK);
    CHECK(f->base.me.GetContinuousStates(c, x, n), fmi2OK);
    if (memcmp(x, saved_x, n * sizeof *x)) die("fmi2SetFMUstate did not restore the states");
    CHECK(f->base.api.FreeFMUstate(c, &state), fmi2OK);
    /* Event mode and back; then the calls of the other interface and bad vectors. */
    CHECK(f->base.me.EnterEventMode(c), fmi2OK);
    CHECK(f->base.me.EnterContinuousTimeMode(c), fmi2OK);
    expect_errors = 1;
    long before = errors_logged;
    CHECK(f->base.api.DoStep(c, d->t[0], 1.0, fmi2True), fmi2Error);
    CHECK(f->base.me.GetDerivatives(c, dx, n + 1), fmi2Error);
    CHECK(f->base.me.SetContinuousStates(c, NULL, n), fmi2Error);
    x[0] = NAN;
    CHECK(f->base.me.SetContinuousStates(c, x, n), fmi2Error);
    if (errors_logged - before != 4) die("%ld ME error messages, expected 4", errors_logged - before);
    errors_logged = before;
    expect_errors = 0;
    CHECK(f->base.api.Terminate(c), fmi2OK);
    f->base.api.FreeInstance(c);
    printf("model exchange: %zu states, nominal of the first %g, battery energy %.1f J\n", n,
           nominal[0], energy);
    return energy;
}

/* ------------------------------------------------------------------ benchmark */

/* The q-quantile (0..1) of n sorted values. */
static double quantile(const double *sorted, size_t n, double q) {
    size_t i = (size_t)(q * (double)(n - 1) + 0.5);
    return sorted[i < n ? i : n - 1];
}

/* The median cost of reading the clock twice back to back, subtracted from each step. */
static double timer_cost_ns(void) {
    enum { N = 20001 };
    static double d[N];
    for (int i = 0; i < N; i++) {
        double a = now_ns();
        d[i] = now_ns() - a;
    }
    qsort(d, N, sizeof(double), compare);
    return d[N / 2];
}

/* The configuration of one benchmarked FMU run. */
typedef struct {
    const char *label;
    const Fmu *fmu;
    int loss_model; /* 1 exact, 2 table; 0 = the FMU has no such parameter */
} Case;

typedef struct {
    double step_median, step_p10, step_p90; /* per step, timer cost subtracted */
    double run_mean, run_min, run_max;      /* whole run / steps, no per-step timers */
    double init_median, init_min, init_max; /* fmi2Instantiate .. ExitInitializationMode */
    HeapCalls heap;                         /* during the per-step FMI calls */
    size_t steps;
} Result;

/* Instantiate (and the loss model) .. fmi2ExitInitializationMode, timed. */
static fmi2Component start(const Case *k, double t0, double *init_ns) {
    double a = now_ns();
    fmi2Component c = instantiate(k->fmu, "host-bench");
    if (k->loss_model) {
        if (k->fmu->vr_loss_model == NO_VR)
            die("%s has no loss_model parameter", k->fmu->base.identifier);
        CHECK(k->fmu->base.api.SetInteger(c, &k->fmu->vr_loss_model, 1, &k->loss_model), fmi2OK);
    }
    initialize(k->fmu, c, t0);
    *init_ns = now_ns() - a;
    return c;
}

/* Samples of one case, filled rep by rep. */
typedef struct {
    double *ns, *run, *init;
    HeapCalls heap;
} Samples;

static void add_heap(HeapCalls *sum, HeapCalls h) {
    sum->malloc += h.malloc, sum->calloc += h.calloc, sum->realloc += h.realloc;
    sum->free += h.free, sum->aligned += h.aligned;
}

/* One rep of a case runs the whole schedule twice, on fresh instances: once timing the
 * whole run (the mean per step, free of timer overhead), once timing every step (the
 * distribution). Heap calls are counted around the FMI calls of every step. */
static void bench_rep(const Case *k, const Demand *d, int r, double timer_ns, Samples *out) {
    size_t steps = d->n - 1;
    double h = d->t[1] - d->t[0], out_values[64];
    fmi2Component c = start(k, d->t[0], &out->init[2 * r]);
    HeapCalls before = heap_snapshot();
    count_heap(1);
    double a = now_ns();
    for (size_t i = 0; i < steps; i++) {
        if (step(k->fmu, c, d, i, h, out_values) != fmi2OK) die("%s: step %zu failed", k->label, i);
    }
    out->run[r] = (now_ns() - a) / (double)steps;
    count_heap(0);
    add_heap(&out->heap, heap_since(before));
    k->fmu->base.api.FreeInstance(c);

    c = start(k, d->t[0], &out->init[2 * r + 1]);
    before = heap_snapshot();
    double *ns = out->ns + (size_t)r * steps;
    for (size_t i = 0; i < steps; i++) {
        count_heap(1);
        double s0 = now_ns();
        fmi2Status s = step(k->fmu, c, d, i, h, out_values);
        double s1 = now_ns();
        count_heap(0);
        if (s != fmi2OK) die("%s: step %zu failed", k->label, i);
        ns[i] = s1 - s0 - timer_ns;
    }
    add_heap(&out->heap, heap_since(before));
    k->fmu->base.api.FreeInstance(c);
}

static Result summarize(Samples *x, size_t steps, int reps) {
    size_t n = steps * (size_t)reps, m = 2 * (size_t)reps;
    qsort(x->ns, n, sizeof(double), compare);
    qsort(x->run, (size_t)reps, sizeof(double), compare);
    qsort(x->init, m, sizeof(double), compare);
    Result res = {quantile(x->ns, n, 0.5), quantile(x->ns, n, 0.1), quantile(x->ns, n, 0.9),
                  quantile(x->run, (size_t)reps, 0.5), x->run[0], x->run[reps - 1],
                  quantile(x->init, m, 0.5) / 1e6, x->init[0] / 1e6, x->init[m - 1] / 1e6,
                  x->heap, 2 * n};
    return res;
}

static void print_result(const Case *k, const Result *r) {
    printf("bench %-5s: step median %6.0f ns (p10 %6.0f, p90 %6.0f) | whole run %6.0f "
           "ns/step (min %.0f, max %.0f) | init median %7.3f ms (min %.3f, max %.3f) | "
           "heap calls ",
           k->label, r->step_median, r->step_p10, r->step_p90, r->run_mean, r->run_min,
           r->run_max, r->init_median, r->init_min, r->init_max);
    if (COUNTING_BUILD)
        printf("%ld in %zu steps (malloc %ld, calloc %ld, realloc %ld, free %ld, aligned %ld)\n",
               heap_total(&r->heap), r->steps, r->heap.malloc, r->heap.calloc,
               r->heap.realloc, r->heap.free, r->heap.aligned);
    else
        printf("not counted (host built without -DCOUNT_ALLOCATIONS)\n");
}

/* The cases selected by --loss-model, the floor first when given. */
static size_t cases(const Fmu *rb, const Fmu *floor_fmu, const char *loss, Case *out) {
    size_t n = 0;
    if (floor_fmu) out[n++] = (Case){"floor", floor_fmu, 0};
    if (!strcmp(loss, "table") || !strcmp(loss, "both")) out[n++] = (Case){"table", rb, 2};
    if (!strcmp(loss, "exact") || !strcmp(loss, "both")) out[n++] = (Case){"exact", rb, 1};
    return n;
}

static void run_bench(const Fmu *rb, const Fmu *floor_fmu, const Demand *raw, double hz,
                      int reps, const char *loss) {
    Demand d = resample(raw, hz);
    size_t steps = d.n - 1;
    double timer = timer_cost_ns();
    printf("bench: %zu steps at %g Hz, %d reps x 2 runs per case (cases interleaved, after "
           "one warm-up run each), single thread; timer cost %.0f ns subtracted from each "
           "step\n", steps, hz, reps, timer);
    Case k[3];
    Samples x[3];
    Result r[3];
    size_t n = cases(rb, floor_fmu, loss, k);
    for (size_t i = 0; i < n; i++) {
        x[i].ns = malloc(steps * (size_t)reps * sizeof(double));
        x[i].run = malloc((size_t)reps * sizeof(double));
        x[i].init = malloc(2 * (size_t)reps * sizeof(double));
        if (!x[i].ns || !x[i].run || !x[i].init) die("out of memory");
        x[i].heap = (HeapCalls){0, 0, 0, 0, 0};
        bench_rep(&k[i], &d, 0, timer, &x[i]); /* warm-up, overwritten by rep 0 */
        x[i].heap = (HeapCalls){0, 0, 0, 0, 0};
    }
    for (int rep = 0; rep < reps; rep++)
        for (size_t i = 0; i < n; i++) bench_rep(&k[i], &d, rep, timer, &x[i]);
    for (size_t i = 0; i < n; i++) {
        r[i] = summarize(&x[i], steps, reps);
        print_result(&k[i], &r[i]);
        free(x[i].ns), free(x[i].run), free(x[i].init);
    }
    if (floor_fmu) {
        for (size_t i = 1; i < n; i++)
            printf("bench %s/floor: %.2fx per-step median, %.2fx whole run\n", k[i].label,
                   r[i].step_median / r[0].step_median, r[i].run_mean / r[0].run_mean);
    }
    free_demand(&d);
}

/* Runs `steps` steps of each case with every heap call counted; non-zero if any. */
static int count_allocations(const Fmu *rb, const Fmu *floor_fmu, const Demand *raw,
                             size_t steps) {
    if (!COUNTING_BUILD) die("--count-allocations needs the host built with -DCOUNT_ALLOCATIONS");
    Demand d = resample(raw, 10.0);
    if (steps > d.n - 1) steps = d.n - 1;
    /* The counter sees the library's heap calls (interposition works): instantiation
     * allocates. */
    HeapCalls before = heap_snapshot();
    count_heap(1);
    fmi2Component probe = instantiate(rb, "host-probe");
    count_heap(0);
    HeapCalls in_instantiate = heap_since(before);
    if (heap_total(&in_instantiate) == 0)
        die("no heap call counted in fmi2Instantiate: malloc interposition is not active");
    printf("heap calls in fmi2Instantiate: %ld (the counter sees the library's calls)\n",
           heap_total(&in_instantiate));
    rb->base.api.FreeInstance(probe);
    Case k[3];
    size_t n = cases(rb, floor_fmu, "both", k);
    int bad = 0;
    for (size_t i = 0; i < n; i++) {
        double init;
        fmi2Component c = start(&k[i], d.t[0], &init);
        double out[64];
        HeapCalls b = heap_snapshot();
        for (size_t s = 0; s < steps; s++) {
            count_heap(1);
            fmi2Status st = step(k[i].fmu, c, &d, s, d.t[1] - d.t[0], out);
            count_heap(0);
            if (st != fmi2OK) die("%s: step %zu failed", k[i].label, s);
        }
        HeapCalls h = heap_since(b);
        k[i].fmu->base.api.FreeInstance(c);
        printf("heap calls %s: %ld in %zu steps (malloc %ld, calloc %ld, realloc %ld, free %ld, "
               "aligned %ld)\n", k[i].label, heap_total(&h), steps, h.malloc, h.calloc,
               h.realloc, h.free, h.aligned);
        bad |= heap_total(&h) != 0;
    }
    free_demand(&d);
    return bad;
}

/* ------------------------------------------------------------------ first run */

/* The value reference of the Real variable `name` (NO_VR if none). */
static fmi2ValueReference real_vr(const Fmu *f, const char *name) {
    return fmi2_vr(&f->base, name);
}

/* One timed life of an instance: fmi2Instantiate (or fmi2Reset of `c`), the parameter set
 * before initialization, initialization, then every sample of the schedule as one step. */
static fmi2Component timed_run(const Fmu *f, const Demand *d, fmi2Component c,
                               fmi2ValueReference set_vr, double set_value, const char *label) {
    double t0 = now_ns();
    if (c) CHECK(f->base.api.Reset(c), fmi2OK);
    else c = instantiate(f, "host-first-run");
    double t1 = now_ns();
    if (set_vr != NO_VR) CHECK(f->base.api.SetReal(c, &set_vr, 1, &set_value), fmi2OK);
    initialize(f, c, d->t[0]);
    double t2 = now_ns();
    run_steps(f, c, d, 0, d->n - 1, NULL);
    double t3 = now_ns();
    printf("first-run %-8s: instantiate %.3f ms | initialize %.3f ms | %zu steps %.3f ms | "
           "total %.3f ms\n", label, (t1 - t0) / 1e6, (t2 - t1) / 1e6, d->n - 1,
           (t3 - t2) / 1e6, (t3 - t0) / 1e6);
    return c;
}

/* The first run of this process, a second instance, and that one again after fmi2Reset. */
static void first_run(const Fmu *f, const Demand *d, const char *set) {
    fmi2ValueReference vr = NO_VR;
    double value = 0;
    if (set) {
        char name[128];
        const char *eq = strchr(set, '=');
        if (!eq || (size_t)(eq - set) >= sizeof name) die("--set %s: NAME=VALUE", set);
        memcpy(name, set, (size_t)(eq - set));
        name[eq - set] = 0;
        value = atof(eq + 1);
        if ((vr = real_vr(f, name)) == NO_VR) die("--set: no Real variable %s", name);
    }
    fmi2Component a = timed_run(f, d, NULL, vr, value, "first");
    fmi2Component b = timed_run(f, d, NULL, vr, value, "second");
    timed_run(f, d, b, vr, value, "reset");
    f->base.api.FreeInstance(a);
    f->base.api.FreeInstance(b);
}

/* The whole schedule on one instance per loss model: an FNV-1a 64 digest of the bits of every
 * Real output after every step, then the final SOC and energy.* outputs as value and bits. */
static void digest(const Fmu *f, const Demand *raw, double hz, const char *loss) {
    Demand d = resample(raw, hz);
    size_t steps = d.n - 1;
    Case k[3];
    size_t n = cases(f, NULL, loss, k);
    for (size_t i = 0; i < n; i++) {
        double init, out[64];
        fmi2Component c = start(&k[i], d.t[0], &init);
        uint64_t h = FNV1A64_START;
        for (size_t s = 0; s < steps; s++) {
            if (step(f, c, &d, s, d.t[s + 1] - d.t[s], out) != fmi2OK)
                die("%s: step %zu failed", k[i].label, s);
            for (size_t j = 0; j < f->n_outputs; j++) h = fnv1a64(h, out[j]);
        }
        printf("digest %s: %zu steps at %g Hz, %zu Real outputs, fnv1a64 %016llx\n", k[i].label,
               steps, hz, f->n_outputs, (unsigned long long)h);
        for (size_t j = 0; j < f->n_outputs; j++) {
            const char *name = f->output_names[j];
            if (strncmp(name, "energy.", 7) && strcmp(name, "battery.soc")) continue;
            printf("final %s %s = %.17g (bits %016llx)\n", k[i].label, name, out[j],
                   bits(out[j]));
        }
        f->base.api.FreeInstance(c);
    }
    free_demand(&d);
}

int main(int argc, char **argv) {
    if (argc < 3) {
        fprintf(stderr, "usage: %s FMU_DIR DEMAND_CSV [--cycles N] | --bench [--floor DIR] "
                        "[--hz H] [--reps R] [--loss-model exact|table|both|none] "
                        "[--logging off|on|calls] | "
                        "--count-allocations [--steps N] [--floor DIR] | --first-run "
                        "[--set NAME=VALUE] | --digest [--hz H] [--loss-model exact|table|both]\n",
                        argv[0]);
        return 2;
    }
    int cycles = 1000, do_bench = 0, do_count = 0, do_first = 0, do_digest = 0, reps = 5;
    const char *set = NULL;
    long steps = 300;
    double hz = 10.0;
    const char *loss = "both", *floor_dir = NULL;
    for (int i = 3; i < argc; i++) {
        if (!strcmp(argv[i], "--cycles") && i + 1 < argc) cycles = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--bench")) do_bench = 1;
        else if (!strcmp(argv[i], "--count-allocations")) do_count = 1;
        else if (!strcmp(argv[i], "--digest")) do_digest = 1;
        else if (!strcmp(argv[i], "--first-run")) do_first = 1;
        else if (!strcmp(argv[i], "--set") && i + 1 < argc) set = argv[++i];
        else if (!strcmp(argv[i], "--steps") && i + 1 < argc) steps = atol(argv[++i]);
        else if (!strcmp(argv[i], "--floor") && i + 1 < argc) floor_dir = argv[++i];
        else if (!strcmp(argv[i], "--hz") && i + 1 < argc) hz = atof(argv[++i]);
        else if (!strcmp(argv[i], "--reps") && i + 1 < argc) reps = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--loss-model") && i + 1 < argc) loss = argv[++i];
        else if (!strcmp(argv[i], "--logging") && i + 1 < argc) {
            const char *m = argv[++i];
            if (!strcmp(m, "off")) logging_mode = LOGGING_OFF;
            else if (!strcmp(m, "on")) logging_mode = LOGGING_ON;
            else if (!strcmp(m, "calls")) logging_mode = LOGGING_CALLS;
            else die("--logging %s: off, on or calls", m);
        }
        else die("unknown argument %s", argv[i]);
    }
    if (reps < 1 || !(hz > 0) || steps < 1) die("--reps, --hz and --steps must be positive");
    if (strcmp(loss, "exact") && strcmp(loss, "table") && strcmp(loss, "both") &&
        strcmp(loss, "none"))
        die("--loss-model %s: exact, table, both or none (the floor FMU only)", loss);
    static Fmu rb, floor_fmu;
    load(&rb, argv[1]);
    if (floor_dir) {
        load(&floor_fmu, floor_dir);
        /* The floor moves as many values per fmi2GetReal as RegenBlend has Real outputs. */
        if (floor_fmu.n_outputs < rb.n_outputs)
            die("the floor FMU has %zu Real outputs, RegenBlend %zu: raise OUTPUTS in "
                "fmu/floor/src/echo.rs", floor_fmu.n_outputs, rb.n_outputs);
        floor_fmu.n_outputs = rb.n_outputs;
    }
    Demand d = read_demand(argv[2]);
    int rc = 0;
    if (do_first) {
        first_run(&rb, &d, set);
    } else if (do_bench) {
        run_bench(&rb, floor_dir ? &floor_fmu : NULL, &d, hz, reps, loss);
    } else if (do_digest) {
        if (!strcmp(loss, "none")) die("--digest needs a loss model: exact, table or both");
        digest(&rb, &d, hz, loss);
    } else if (do_count) {
        rc = count_allocations(&rb, floor_dir ? &floor_fmu : NULL, &d, (size_t)steps);
    } else {
        if (rb.vr_soc == NO_VR || rb.vr_battery_energy == NO_VR || rb.vr_loss_model == NO_VR)
            die("the check run needs RegenBlend's battery.soc, energy.battery and loss_model");
        rc = check_run(&rb, &d, cycles);
        if (rb.base.has_me) {
            double me_energy = me_run(&rb, &d);
            if (me_energy != cs_energy)
                die("Model Exchange battery energy %.17g J, Co-Simulation %.17g J", me_energy,
                    cs_energy);
            printf("model exchange = co-simulation, bit for bit\n");
        }
    }
    free_demand(&d);
    fmi2_unload(&rb.base);
    if (floor_dir) fmi2_unload(&floor_fmu.base);
    if (!do_bench && !do_count && !do_first && !do_digest && errors_logged != 7)
        die("%ld error messages in all, expected 7", errors_logged);
    if (rc == 0) printf("ok\n");
    return rc;
}

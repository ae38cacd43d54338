/* A plain C host for the RegenBlend FMU: dlopens binaries/linux64/RegenBlend.so from an
 * unzipped FMU and drives it the way a simulation tool does. Run under valgrind memcheck by
 * tests/python/test_c_host.py; also the per-step benchmark (--bench) of issue 7.
 *
 *   host FMU_DIR DEMAND_CSV [--cycles N]           check run (schedule, FMU states, cycles)
 *   host FMU_DIR DEMAND_CSV --bench [--hz H] [--reps R] [--loss-model exact|table|both]
 *
 * DEMAND_CSV is `regenblend demand --schedule NAME --csv FILE` output
 * (time_s,speed_m_s,drive_force_n,brake_force_n). The check run exits non-zero on any
 * unexpected status; the benchmark prints the median cost of one step (fmi2SetReal of the
 * 3 inputs + fmi2DoStep + fmi2GetReal of every Real output) in ns.
 *
 * The FMI 2.0 types are declared here (the standard's headers are not vendored). */
#define _POSIX_C_SOURCE 200809L
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char *fmi2String;
typedef char fmi2Byte;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef enum { fmi2DoStepStatus, fmi2PendingStatus, fmi2LastSuccessfulTime, fmi2Terminated } fmi2StatusKind;
#define fmi2True 1
#define fmi2False 0

typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String,
                                   fmi2String, ...);
typedef struct {
    fmi2CallbackLogger logger;
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(fmi2ComponentEnvironment, fmi2Status);
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

/* ------------------------------------------------------------------ the 34 functions */

static struct {
    const char *(*GetTypesPlatform)(void);
    const char *(*GetVersion)(void);
    fmi2Status (*SetDebugLogging)(fmi2Component, fmi2Boolean, size_t, const fmi2String[]);
    fmi2Component (*Instantiate)(fmi2String, fmi2Type, fmi2String, fmi2String,
                                 const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
    void (*FreeInstance)(fmi2Component);
    fmi2Status (*SetupExperiment)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean,
                                  fmi2Real);
    fmi2Status (*EnterInitializationMode)(fmi2Component);
    fmi2Status (*ExitInitializationMode)(fmi2Component);
    fmi2Status (*Terminate)(fmi2Component);
    fmi2Status (*Reset)(fmi2Component);
    fmi2Status (*GetReal)(fmi2Component, const fmi2ValueReference[], size_t, fmi2Real[]);
    fmi2Status (*GetInteger)(fmi2Component, const fmi2ValueReference[], size_t, fmi2Integer[]);
    fmi2Status (*GetBoolean)(fmi2Component, const fmi2ValueReference[], size_t, fmi2Boolean[]);
    fmi2Status (*GetString)(fmi2Component, const fmi2ValueReference[], size_t, fmi2String[]);
    fmi2Status (*SetReal)(fmi2Component, const fmi2ValueReference[], size_t, const fmi2Real[]);
    fmi2Status (*SetInteger)(fmi2Component, const fmi2ValueReference[], size_t,
                             const fmi2Integer[]);
    fmi2Status (*SetBoolean)(fmi2Component, const fmi2ValueReference[], size_t,
                             const fmi2Boolean[]);
    fmi2Status (*SetString)(fmi2Component, const fmi2ValueReference[], size_t,
                            const fmi2String[]);
    fmi2Status (*GetFMUstate)(fmi2Component, fmi2FMUstate *);
    fmi2Status (*SetFMUstate)(fmi2Component, fmi2FMUstate);
    fmi2Status (*FreeFMUstate)(fmi2Component, fmi2FMUstate *);
    fmi2Status (*SerializedFMUstateSize)(fmi2Component, fmi2FMUstate, size_t *);
    fmi2Status (*SerializeFMUstate)(fmi2Component, fmi2FMUstate, fmi2Byte[], size_t);
    fmi2Status (*DeSerializeFMUstate)(fmi2Component, const fmi2Byte[], size_t, fmi2FMUstate *);
    fmi2Status (*GetDirectionalDerivative)(fmi2Component, const fmi2ValueReference[], size_t,
                                           const fmi2ValueReference[], size_t, const fmi2Real[],
                                           fmi2Real[]);
    fmi2Status (*SetRealInputDerivatives)(fmi2Component, const fmi2ValueReference[], size_t,
                                          const fmi2Integer[], const fmi2Real[]);
    fmi2Status (*GetRealOutputDerivatives)(fmi2Component, const fmi2ValueReference[], size_t,
                                           const fmi2Integer[], fmi2Real[]);
    fmi2Status (*DoStep)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
    fmi2Status (*CancelStep)(fmi2Component);
    fmi2Status (*GetStatus)(fmi2Component, fmi2StatusKind, fmi2Status *);
    fmi2Status (*GetRealStatus)(fmi2Component, fmi2StatusKind, fmi2Real *);
    fmi2Status (*GetIntegerStatus)(fmi2Component, fmi2StatusKind, fmi2Integer *);
    fmi2Status (*GetBooleanStatus)(fmi2Component, fmi2StatusKind, fmi2Boolean *);
    fmi2Status (*GetStringStatus)(fmi2Component, fmi2StatusKind, fmi2String *);
} fmi;

static void *library;

static void die(const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "host: ");
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, "\n");
    va_end(ap);
    exit(2);
}

static void load(const char *fmu_dir) {
    char path[4096];
    snprintf(path, sizeof path, "%s/binaries/linux64/RegenBlend.so", fmu_dir);
    library = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!library) die("dlopen %s: %s", path, dlerror());
#define BIND(name)                                                                  \
    do {                                                                            \
        *(void **)(&fmi.name) = dlsym(library, "fmi2" #name);                       \
        if (!fmi.name) die("the FMU does not export fmi2" #name);                   \
    } while (0)
    BIND(GetTypesPlatform); BIND(GetVersion); BIND(SetDebugLogging); BIND(Instantiate);
    BIND(FreeInstance); BIND(SetupExperiment); BIND(EnterInitializationMode);
    BIND(ExitInitializationMode); BIND(Terminate); BIND(Reset); BIND(GetReal);
    BIND(GetInteger); BIND(GetBoolean); BIND(GetString); BIND(SetReal); BIND(SetInteger);
    BIND(SetBoolean); BIND(SetString); BIND(GetFMUstate); BIND(SetFMUstate);
    BIND(FreeFMUstate); BIND(SerializedFMUstateSize); BIND(SerializeFMUstate);
    BIND(DeSerializeFMUstate); BIND(GetDirectionalDerivative); BIND(SetRealInputDerivatives);
    BIND(GetRealOutputDerivatives); BIND(DoStep); BIND(CancelStep); BIND(GetStatus);
    BIND(GetRealStatus); BIND(GetIntegerStatus); BIND(GetBooleanStatus);
    BIND(GetStringStatus);
#undef BIND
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

/* ------------------------------------------------------------------ modelDescription */

static char *read_file(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) die("cannot open %s", path);
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *text = malloc((size_t)n + 1);
    if (!text || fread(text, 1, (size_t)n, f) != (size_t)n) die("cannot read %s", path);
    text[n] = 0;
    fclose(f);
    return text;
}

/* The value of attribute `name` inside the element starting at `element`. */
static int attribute(const char *element, const char *name, char *out, size_t size) {
    const char *end = strchr(element, '>');
    char key[64];
    snprintf(key, sizeof key, " %s=\"", name);
    const char *p = strstr(element, key);
    if (!p || (end && p > end)) return 0;
    p += strlen(key);
    const char *q = strchr(p, '"');
    size_t n = (size_t)(q - p) < size - 1 ? (size_t)(q - p) : size - 1;
    memcpy(out, p, n);
    out[n] = 0;
    return 1;
}

static char guid[128];
static fmi2ValueReference vr_speed, vr_drive, vr_brake, vr_soc, vr_battery_energy,
    vr_loss_model, vr_time;
static fmi2ValueReference outputs[64];
static size_t n_outputs;

static void read_model_description(const char *fmu_dir) {
    char path[4096];
    snprintf(path, sizeof path, "%s/modelDescription.xml", fmu_dir);
    char *xml = read_file(path);
    const char *root = strstr(xml, "<fmiModelDescription");
    if (!root || !attribute(root, "guid", guid, sizeof guid)) die("no guid in %s", path);
    int found = 0;
    for (const char *p = strstr(xml, "<ScalarVariable"); p; p = strstr(p + 1, "<ScalarVariable")) {
        char name[128], vr[32], causality[32] = "local";
        if (!attribute(p, "name", name, sizeof name) || !attribute(p, "valueReference", vr, sizeof vr))
            continue;
        attribute(p, "causality", causality, sizeof causality);
        fmi2ValueReference v = (fmi2ValueReference)strtoul(vr, NULL, 10);
        const char *child = strchr(p, '>') + 1;
        while (*child == ' ' || *child == '\n' || *child == '\r') child++;
        int is_real = strncmp(child, "<Real", 5) == 0;
        if (!strcmp(name, "speed")) vr_speed = v, found++;
        if (!strcmp(name, "drive_demand")) vr_drive = v, found++;
        if (!strcmp(name, "brake_demand")) vr_brake = v, found++;
        if (!strcmp(name, "battery.soc")) vr_soc = v, found++;
        if (!strcmp(name, "energy.battery")) vr_battery_energy = v, found++;
        if (!strcmp(name, "loss_model")) vr_loss_model = v, found++;
        if (!strcmp(name, "time")) vr_time = v, found++;
        if (!strcmp(causality, "output") && is_real) {
            if (n_outputs == sizeof outputs / sizeof outputs[0]) die("too many outputs");
            outputs[n_outputs++] = v;
        }
    }
    free(xml);
    if (found != 7 || n_outputs == 0) die("modelDescription lacks the expected variables");
}

/* ------------------------------------------------------------------ the schedule */

typedef struct {
    size_t n;
    double *t, *speed, *drive, *brake;
} Demand;

static Demand read_demand(const char *path) {
    FILE *f = fopen(path, "r");
    if (!f) die("cannot open %s", path);
    Demand d = {0};
    size_t cap = 0;
    char line[512];
    if (!fgets(line, sizeof line, f)) die("%s is empty", path);
    while (fgets(line, sizeof line, f)) {
        double t, v, fd, fb;
        if (sscanf(line, "%lf,%lf,%lf,%lf", &t, &v, &fd, &fb) != 4) die("bad line in %s: %s", path, line);
        if (d.n == cap) {
            cap = cap ? 2 * cap : 1024;
            d.t = realloc(d.t, cap * sizeof *d.t);
            d.speed = realloc(d.speed, cap * sizeof *d.speed);
            d.drive = realloc(d.drive, cap * sizeof *d.drive);
            d.brake = realloc(d.brake, cap * sizeof *d.brake);
            if (!d.t || !d.speed || !d.drive || !d.brake) die("out of memory");
        }
        d.t[d.n] = t, d.speed[d.n] = v, d.drive[d.n] = fd, d.brake[d.n] = fb;
        d.n++;
    }
    fclose(f);
    if (d.n < 2) die("%s has fewer than 2 samples", path);
    return d;
}

static void free_demand(Demand *d) {
    free(d->t), free(d->speed), free(d->drive), free(d->brake);
}

/* The demand resampled at `hz` (linear interpolation between the schedule's samples). */
static Demand resample(const Demand *d, double hz) {
    double t0 = d->t[0], t1 = d->t[d->n - 1];
    size_t n = (size_t)floor((t1 - t0) * hz + 1e-9) + 1;
    Demand r = {n, malloc(n * sizeof(double)), malloc(n * sizeof(double)),
                malloc(n * sizeof(double)), malloc(n * sizeof(double))};
    if (!r.t || !r.speed || !r.drive || !r.brake) die("out of memory");
    size_t j = 0;
    for (size_t k = 0; k < n; k++) {
        double t = t0 + (double)k / hz;
        while (j + 2 < d->n && d->t[j + 1] <= t) j++;
        double w = (t - d->t[j]) / (d->t[j + 1] - d->t[j]);
        if (w < 0) w = 0;
        if (w > 1) w = 1;
        r.t[k] = t;
        r.speed[k] = d->speed[j] + w * (d->speed[j + 1] - d->speed[j]);
        r.drive[k] = d->drive[j] + w * (d->drive[j + 1] - d->drive[j]);
        r.brake[k] = d->brake[j] + w * (d->brake[j + 1] - d->brake[j]);
    }
    return r;
}

/* ------------------------------------------------------------------ checks */

static char resource_uri[4200];

#define CHECK(call, expected)                                                          \
    do {                                                                               \
        fmi2Status s_ = (call);                                                        \
        if (s_ != (expected)) die("%s:%d: %s returned %d, expected %d", __FILE__,      \
                                  __LINE__, #call, (int)s_, (int)(expected));          \
    } while (0)

static fmi2Component instantiate(const char *name) {
    fmi2Component c = fmi.Instantiate(name, fmi2CoSimulation, guid, resource_uri, &callbacks,
                                      fmi2False, fmi2False);
    if (!c) die("fmi2Instantiate(%s) failed", name);
    return c;
}

static void initialize(fmi2Component c, double start) {
    CHECK(fmi.SetupExperiment(c, fmi2False, 0.0, start, fmi2False, 0.0), fmi2OK);
    CHECK(fmi.EnterInitializationMode(c), fmi2OK);
    CHECK(fmi.ExitInitializationMode(c), fmi2OK);
}

/* One step: the 3 inputs, fmi2DoStep, every Real output. */
static fmi2Status step(fmi2Component c, const Demand *d, size_t k, double h, double *out) {
    const fmi2ValueReference in_vr[3] = {vr_speed, vr_drive, vr_brake};
    const double in[3] = {d->speed[k], d->drive[k], d->brake[k]};
    fmi2Status s = fmi.SetReal(c, in_vr, 3, in);
    if (s != fmi2OK) return s;
    s = fmi.DoStep(c, d->t[k], h, fmi2True);
    if (s != fmi2OK) return s;
    return fmi.GetReal(c, outputs, n_outputs, out);
}

/* Steps `from` to `to`; the outputs of each step go to `trace` (rows of n_outputs) when it
 * is not NULL, which must then hold to - from rows. */
static void run_steps(fmi2Component c, const Demand *d, size_t from, size_t to, double *trace) {
    double out[64];
    for (size_t k = from; k < to; k++) {
        double *row = trace ? trace + (k - from) * n_outputs : out;
        CHECK(step(c, d, k, d->t[k + 1] - d->t[k], row), fmi2OK);
    }
}

/* The whole schedule, FMU states (get/set/serialize/deserialize, across instances) and
 * instantiate/free cycles. */
static int check_run(const Demand *d, int cycles) {
    double out[64];
    size_t last = d->n - 1, mid = last / 2, len = last - mid < 100 ? last - mid : 100;
    double *a = malloc(len * n_outputs * sizeof(double));
    double *b = malloc(len * n_outputs * sizeof(double));
    if (!a || !b) die("out of memory");

    if (strcmp(fmi.GetVersion(), "2.0") || strcmp(fmi.GetTypesPlatform(), "default"))
        die("wrong version or types platform");
    fmi2Component c = instantiate("host-schedule");
    initialize(c, d->t[0]);
    run_steps(c, d, 0, mid, NULL);

    /* Save, serialize, deserialize. */
    fmi2FMUstate saved = NULL, copy = NULL;
    size_t size = 0;
    CHECK(fmi.GetFMUstate(c, &saved), fmi2OK);
    CHECK(fmi.GetFMUstate(c, &saved), fmi2OK); /* overwrite in place */
    CHECK(fmi.SerializedFMUstateSize(c, saved, &size), fmi2OK);
    fmi2Byte *bytes = malloc(size);
    if (!bytes) die("out of memory");
    CHECK(fmi.SerializeFMUstate(c, saved, bytes, size), fmi2OK);
    CHECK(fmi.DeSerializeFMUstate(c, bytes, size, &copy), fmi2OK);
    CHECK(fmi.DeSerializeFMUstate(c, bytes, size, &copy), fmi2OK); /* overwrite in place */

    /* Continue, restore, continue again: the same outputs. */
    run_steps(c, d, mid, mid + len, a);
    CHECK(fmi.SetFMUstate(c, saved), fmi2OK);
    run_steps(c, d, mid, mid + len, b);
    if (memcmp(a, b, len * n_outputs * sizeof(double))) die("restored state diverges");

    /* The deserialized state in a second instance: the same outputs again. */
    fmi2Component c2 = instantiate("host-second");
    CHECK(fmi.SetFMUstate(c2, copy), fmi2OK);
    run_steps(c2, d, mid, mid + len, b);
    if (memcmp(a, b, len * n_outputs * sizeof(double))) die("state in another instance diverges");
    CHECK(fmi.FreeFMUstate(c2, &copy), fmi2OK);
    if (copy) die("fmi2FreeFMUstate left the pointer set");
    fmi.FreeInstance(c2);

    /* Finish the schedule from the restored point. */
    CHECK(fmi.SetFMUstate(c, saved), fmi2OK);
    CHECK(fmi.FreeFMUstate(c, &saved), fmi2OK);
    run_steps(c, d, mid, last, NULL);
    fmi2Real status_time = 0, soc = 0, energy = 0;
    CHECK(fmi.GetRealStatus(c, fmi2LastSuccessfulTime, &status_time), fmi2OK);
    CHECK(fmi.GetReal(c, &vr_soc, 1, &soc), fmi2OK);
    CHECK(fmi.GetReal(c, &vr_battery_energy, 1, &energy), fmi2OK);
    if (fabs(status_time - d->t[last]) > 1e-6) die("time %g, expected %g", status_time, d->t[last]);
    printf("schedule: %zu steps, end time %g s, SOC %.6f, battery energy %.1f J\n", last,
           status_time, soc, energy);

    /* Rejected calls and their messages (error paths allocate too). */
    expect_errors = 1;
    long before = errors_logged;
    const fmi2ValueReference bad_vr = 99999;
    const double nan_value = NAN;
    CHECK(fmi.GetReal(c, NULL, 3, out), fmi2Error);
    CHECK(fmi.SetReal(c, &bad_vr, 1, &nan_value), fmi2Error);
    CHECK(fmi.SetReal(c, &vr_speed, 1, &nan_value), fmi2Error);
    CHECK(fmi.ExitInitializationMode(c), fmi2Error);
    CHECK(fmi.DoStep(c, 0.0, -1.0, fmi2True), fmi2Error);
    CHECK(fmi.DeSerializeFMUstate(c, bytes, 10, &copy), fmi2Error);
    CHECK(fmi.GetDirectionalDerivative(c, NULL, 0, NULL, 0, NULL, NULL), fmi2Error);
    CHECK(fmi.DoStep(NULL, 0.0, 1.0, fmi2True), fmi2Error);
    if (errors_logged - before != 7) die("%ld error messages, expected 7", errors_logged - before);
    fmi.FreeInstance(NULL);
    expect_errors = 0;

    CHECK(fmi.Terminate(c), fmi2OK);
    CHECK(fmi.Reset(c), fmi2OK);
    initialize(c, d->t[0]);
    run_steps(c, d, 0, len, b);
    fmi.FreeInstance(c);
    free(bytes);

    /* Instantiate/free cycles, each setting inputs and taking and dropping a state; every
     * 100th also initializes and steps. */
    for (int i = 0; i < cycles; i++) {
        fmi2Component ci = instantiate("host-cycle");
        const fmi2ValueReference in_vr[3] = {vr_speed, vr_drive, vr_brake};
        const double in[3] = {10.0, 300.0, 0.0};
        CHECK(fmi.SetReal(ci, in_vr, 3, in), fmi2OK);
        fmi2FMUstate s = NULL;
        CHECK(fmi.GetFMUstate(ci, &s), fmi2OK);
        CHECK(fmi.FreeFMUstate(ci, &s), fmi2OK);
        if (i % 100 == 0) {
            initialize(ci, 0.0);
            run_steps(ci, d, 0, 10, NULL);
        }
        fmi.FreeInstance(ci);
    }
    printf("cycles: %d instantiate/free\n", cycles);
    free(a);
    free(b);
    return 0;
}

/* ------------------------------------------------------------------ benchmark */

static double now_ns(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static int compare(const void *x, const void *y) {
    double a = *(const double *)x, b = *(const double *)y;
    return (a > b) - (a < b);
}

static void bench(const Demand *raw, double hz, int reps, int loss_model) {
    Demand d = resample(raw, hz);
    size_t steps = d.n - 1;
    double *ns = malloc(steps * (size_t)reps * sizeof(double));
    double out[64];
    if (!ns) die("out of memory");
    double t_init = 0, t_total = 0;
    for (int r = 0; r < reps; r++) {
        fmi2Component c = instantiate("host-bench");
        CHECK(fmi.SetInteger(c, &vr_loss_model, 1, &loss_model), fmi2OK);
        double t0 = now_ns();
        initialize(c, d.t[0]);
        t_init += now_ns() - t0;
        double h = 1.0 / hz;
        double run0 = now_ns();
        for (size_t k = 0; k < steps; k++) {
            double s0 = now_ns();
            CHECK(step(c, &d, k, h, out), fmi2OK);
            ns[(size_t)r * steps + k] = now_ns() - s0;
        }
        t_total += now_ns() - run0;
        fmi.FreeInstance(c);
    }
    size_t n = steps * (size_t)reps;
    qsort(ns, n, sizeof(double), compare);
    printf("bench %s: %zu steps x %d at %g Hz: median %.0f ns/step, p90 %.0f ns, "
           "mean %.0f ns (whole run), initialization %.1f ms\n",
           loss_model == 1 ? "exact" : "table", steps, reps, hz, ns[n / 2], ns[n * 9 / 10],
           t_total / (double)n, t_init / reps / 1e6);
    free(ns);
    free_demand(&d);
}

int main(int argc, char **argv) {
    if (argc < 3) {
        fprintf(stderr, "usage: %s FMU_DIR DEMAND_CSV [--cycles N] | [--bench [--hz H] "
                        "[--reps R] [--loss-model exact|table|both]]\n", argv[0]);
        return 2;
    }
    const char *dir = argv[1];
    int cycles = 1000, do_bench = 0, reps = 3;
    double hz = 10.0;
    const char *loss = "both";
    for (int i = 3; i < argc; i++) {
        if (!strcmp(argv[i], "--cycles") && i + 1 < argc) cycles = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--bench")) do_bench = 1;
        else if (!strcmp(argv[i], "--hz") && i + 1 < argc) hz = atof(argv[++i]);
        else if (!strcmp(argv[i], "--reps") && i + 1 < argc) reps = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--loss-model") && i + 1 < argc) loss = argv[++i];
        else die("unknown argument %s", argv[i]);
    }
    if (dir[0] != '/') die("FMU_DIR must be an absolute path");
    snprintf(resource_uri, sizeof resource_uri, "file://%s/resources", dir);
    load(dir);
    read_model_description(dir);
    Demand d = read_demand(argv[2]);
    int rc = 0;
    if (do_bench) {
        if (strcmp(loss, "table")) bench(&d, hz, reps, 1);
        if (strcmp(loss, "exact")) bench(&d, hz, reps, 2);
    } else {
        rc = check_run(&d, cycles);
    }
    free_demand(&d);
    dlclose(library);
    if (!do_bench && errors_logged != 7) die("%ld error messages in all, expected 7", errors_logged);
    printf("ok\n");
    return rc;
}

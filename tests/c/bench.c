/* The per-step cost of RegenBlend against the Reference FMU Feedthrough, the FMU that does
 * nothing but move values, through FMI 2.0 and FMI 3.0 in one host and one run.
 *
 *   bench FT2_DIR RB2_DIR FT3_DIR RB3_DIR DEMAND_CSV [--hz H] [--reps R]
 *        wall clock: after one warm-up run of every case, R reps of the six cases in an
 *        order that rotates by one case per rep, each a whole schedule on a fresh instance;
 *        prints each case's median ns per step and, per rep, RegenBlend's time over the
 *        Feedthrough's of the same standard and rep, as the median of those ratios
 *   bench FT2_DIR RB2_DIR FT3_DIR RB3_DIR DEMAND_CSV [--hz H] --run CASE [--reps R]
 *        R whole schedules (default 1) of CASE (fmi2-feedthrough, fmi2-table, fmi2-exact,
 *        fmi3-feedthrough, fmi3-table, fmi3-exact) in measured_fmi2 / measured_fmi3, for
 *        valgrind --tool=callgrind --collect-atstart=no --toggle-collect=measured_fmi*:
 *        the instructions of the steps alone (tests/c/bench.sh divides by the steps), or
 *        for a sampling profiler (bench.sh --profile)
 *
 * One step, for every case alike: the Set of 3 Float64 values (fmi2SetReal, fmi3SetFloat64;
 * RegenBlend: speed, drive_demand, brake_demand; Feedthrough: Float64_continuous_input,
 * Float64_discrete_input, Float64_tunable_parameter, given the same values), the DoStep from
 * t_k = t0 + k h over h = 1/H, the Get of 3 Float64 values (RegenBlend: battery.current,
 * machine.torque, friction.torque_at_wheels; Feedthrough: Float64_continuous_output,
 * Float64_discrete_output, Float64_tunable_parameter). Every status must be OK (and
 * fmi3DoStep's out-arguments say no event, no termination, no early return), or the run
 * stops naming the step. The inputs are the schedule's, resampled to H Hz (FTP at 10 Hz:
 * 18 740 steps, braking about a third of the time), so they change every step. Instances
 * are made with loggingOn = false, RegenBlend's loss_model set to table or exact. Directories
 * are absolute paths. */
#define _GNU_SOURCE
#define HOST_NAME "bench"
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3.h"
#include "host_common.h"

/* One case: an FMU of one standard, the variables of a step, RegenBlend's loss model. */
typedef struct {
    const char *label;
    int standard; /* 2 or 3 */
    const Fmi2Fmu *fmu2;
    const Fmi3Fmu *fmu3;
    unsigned in[3], out[3];
    int64_t loss_model; /* 1 exact, 2 table; 0: the Feedthrough, which has none */
    unsigned vr_loss_model;
} Case;

static void logger2(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                    fmi2String category, fmi2String message, ...) {
    (void)env, (void)category;
    fprintf(stderr, "[%s] %d: %s\n", name, (int)status, message);
}

static void logger3(void *env, fmi3Status status, const char *category, const char *message) {
    (void)env, (void)category;
    fprintf(stderr, "[fmi3] %d: %s\n", (int)status, message);
}

static const fmi2CallbackFunctions callbacks2 = {logger2, calloc, free, NULL, NULL};

/* A fresh instance of the case, initialized at t0. */
static void *start(const Case *k, double t0) {
    if (k->standard == 2) {
        const Fmi *api = &k->fmu2->api;
        fmi2Component c = api->Instantiate(k->label, fmi2CoSimulation, k->fmu2->guid,
                                           k->fmu2->resource_uri, &callbacks2, fmi2False,
                                           fmi2False);
        if (!c) die("%s: fmi2Instantiate failed", k->label);
        fmi2Integer mode = (fmi2Integer)k->loss_model;
        if ((k->loss_model && api->SetInteger(c, &k->vr_loss_model, 1, &mode)) ||
            api->SetupExperiment(c, fmi2False, 0.0, t0, fmi2False, 0.0) ||
            api->EnterInitializationMode(c) || api->ExitInitializationMode(c))
            die("%s: initialization failed", k->label);
        return c;
    }
    const Fmi3 *api = &k->fmu3->api;
    fmi3Instance c = api->InstantiateCoSimulation(k->label, k->fmu3->token, k->fmu3->resources,
                                                  false, false, false, false, NULL, 0, NULL,
                                                  logger3, NULL);
    if (!c) die("%s: fmi3InstantiateCoSimulation failed", k->label);
    if ((k->loss_model && api->SetInt64(c, &k->vr_loss_model, 1, &k->loss_model, 1)) ||
        api->EnterInitializationMode(c, false, 0.0, t0, false, 0.0) ||
        api->ExitInitializationMode(c))
        die("%s: initialization failed", k->label);
    return c;
}

static void stop(const Case *k, void *c) {
    if (k->standard == 2) k->fmu2->api.FreeInstance(c);
    else k->fmu3->api.FreeInstance(c);
}

/* The last values read, so that no Get is without a reader. */
static double sink[3];

/* The steps of one FMI 2.0 run: the number of steps that returned OK (all: `steps`). */
__attribute__((noinline)) size_t measured_fmi2(const Case *k, fmi2Component c, const Demand *d,
                                               size_t steps) {
    const Fmi *api = &k->fmu2->api;
    double h = d->t[1] - d->t[0], t0 = d->t[0];
    for (size_t i = 0; i < steps; i++) {
        const double in[3] = {d->speed[i], d->drive[i], d->brake[i]};
        if (api->SetReal(c, k->in, 3, in) != fmi2OK ||
            api->DoStep(c, t0 + (double)i * h, h, fmi2True) != fmi2OK ||
            api->GetReal(c, k->out, 3, sink) != fmi2OK)
            return i;
    }
    return steps;
}

/* The steps of one FMI 3.0 run, as measured_fmi2. */
__attribute__((noinline)) size_t measured_fmi3(const Case *k, fmi3Instance c, const Demand *d,
                                               size_t steps) {
    const Fmi3 *api = &k->fmu3->api;
    double h = d->t[1] - d->t[0], t0 = d->t[0], reached;
    bool event, terminate, early;
    for (size_t i = 0; i < steps; i++) {
        const double in[3] = {d->speed[i], d->drive[i], d->brake[i]};
        if (api->SetFloat64(c, k->in, 3, in, 3) != fmi3OK ||
            api->DoStep(c, t0 + (double)i * h, h, true, &event, &terminate, &early,
                        &reached) != fmi3OK ||
            event || terminate || early ||
            api->GetFloat64(c, k->out, 3, sink, 3) != fmi3OK)
            return i;
    }
    return steps;
}

/* One whole run of the case on a fresh instance: ns per step (instantiation not timed). */
static double run(const Case *k, const Demand *d) {
    size_t steps = d->n - 1, done;
    void *c = start(k, d->t[0]);
    double a = now_ns();
    done = k->standard == 2 ? measured_fmi2(k, c, d, steps) : measured_fmi3(k, c, d, steps);
    double ns = (now_ns() - a) / (double)steps;
    if (done != steps) die("%s: step %zu (t = %g s) did not return OK", k->label, done, d->t[done]);
    stop(k, c);
    return ns;
}

static double median(double *x, size_t n) {
    qsort(x, n, sizeof *x, compare);
    return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

enum { CASES = 6 };

/* The six cases: per standard the Feedthrough first, then table and exact mode. */
static void cases(Case *k, const Fmi2Fmu *ft2, const Fmi2Fmu *rb2, const Fmi3Fmu *ft3,
                  const Fmi3Fmu *rb3) {
    static const char *const rb_in[3] = {"speed", "drive_demand", "brake_demand"};
    static const char *const rb_out[3] = {"battery.current", "machine.torque",
                                          "friction.torque_at_wheels"};
    static const char *const ft_in[3] = {"Float64_continuous_input", "Float64_discrete_input",
                                         "Float64_tunable_parameter"};
    static const char *const ft_out[3] = {"Float64_continuous_output", "Float64_discrete_output",
                                          "Float64_tunable_parameter"};
    static const char *const labels[CASES] = {"fmi2-feedthrough", "fmi2-table", "fmi2-exact",
                                              "fmi3-feedthrough", "fmi3-table", "fmi3-exact"};
    for (int i = 0; i < CASES; i++) {
        int standard = i < 3 ? 2 : 3, feedthrough = i % 3 == 0;
        const char *xml = standard == 2 ? (feedthrough ? ft2 : rb2)->xml
                                        : (feedthrough ? ft3 : rb3)->xml;
        Case c = {labels[i], standard, feedthrough ? ft2 : rb2, feedthrough ? ft3 : rb3,
                  {0, 0, 0}, {0, 0, 0}, feedthrough ? 0 : i % 3 == 1 ? 2 : 1, 0};
        for (int j = 0; j < 3; j++) {
            c.in[j] = fmi3_vr(xml, (feedthrough ? ft_in : rb_in)[j]);
            c.out[j] = fmi3_vr(xml, (feedthrough ? ft_out : rb_out)[j]);
        }
        if (!feedthrough) c.vr_loss_model = fmi3_vr(xml, "loss_model");
        k[i] = c;
    }
}

static void wall_clock(const Case *k, const Demand *d, int reps) {
    printf("wall clock: %zu steps per run, %d reps of the six cases (the order rotating by one "
           "case per rep) after one warm-up run each, single thread\n", d->n - 1, reps);
    double *ns[CASES], *ratio[CASES];
    for (int i = 0; i < CASES; i++) {
        ns[i] = malloc((size_t)reps * sizeof(double));
        ratio[i] = malloc((size_t)reps * sizeof(double));
        if (!ns[i] || !ratio[i]) die("out of memory");
        run(&k[i], d);
    }
    for (int r = 0; r < reps; r++)
        for (int j = 0; j < CASES; j++) {
            int i = (j + r) % CASES;
            ns[i][r] = run(&k[i], d);
        }
    for (int i = 0; i < CASES; i++) {
        int ft = i - i % 3;
        for (int r = 0; r < reps; r++) ratio[i][r] = ns[i][r] / ns[ft][r];
    }
    for (int i = 0; i < CASES; i++) {
        double m = median(ns[i], (size_t)reps);
        if (i % 3 == 0) printf("wall %-16s %8.1f ns/step\n", k[i].label, m);
        else
            printf("wall %-16s %8.1f ns/step  ratio to the Feedthrough %.3f (median of %d "
                   "reps)\n", k[i].label, m, median(ratio[i], (size_t)reps), reps);
        free(ns[i]), free(ratio[i]);
    }
}

int main(int argc, char **argv) {
    if (argc < 6) {
        fprintf(stderr, "usage: %s FT2_DIR RB2_DIR FT3_DIR RB3_DIR DEMAND_CSV [--hz H] "
                        "[--reps R | --run CASE]\n", argv[0]);
        return 2;
    }
    double hz = 10.0;
    int reps = -1; /* not given: 11 for the wall clock, 1 for --run */
    const char *only = NULL;
    for (int i = 6; i < argc; i++) {
        if (!strcmp(argv[i], "--hz") && i + 1 < argc) hz = atof(argv[++i]);
        else if (!strcmp(argv[i], "--reps") && i + 1 < argc) reps = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--run") && i + 1 < argc) only = argv[++i];
        else die("unknown argument %s", argv[i]);
    }
    if (!(hz > 0) || (reps != -1 && reps < 1)) die("--hz and --reps must be positive");
    if (reps == -1) reps = only ? 1 : 11;
    static Fmi2Fmu ft2, rb2;
    static Fmi3Fmu ft3, rb3;
    fmi2_load(&ft2, argv[1]);
    fmi2_load(&rb2, argv[2]);
    fmi3_load(&ft3, argv[3]);
    fmi3_load(&rb3, argv[4]);
    Demand raw = read_demand(argv[5]), d = resample(&raw, hz);
    Case k[CASES];
    cases(k, &ft2, &rb2, &ft3, &rb3);
    if (only) {
        int i = 0;
        while (i < CASES && strcmp(k[i].label, only)) i++;
        if (i == CASES) die("--run %s: no such case", only);
        for (int r = 0; r < reps; r++) run(&k[i], &d);
        printf("ran %s: %zu steps\n", only, (size_t)reps * (d.n - 1));
    } else {
        wall_clock(k, &d, reps);
    }
    free_demand(&d);
    free_demand(&raw);
    fmi2_unload(&ft2), fmi2_unload(&rb2), fmi3_unload(&ft3), fmi3_unload(&rb3);
    return 0;
}

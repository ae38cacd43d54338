/* The closed loop of RegenBlendVehicle.ssp in C: RegenBlend and RegenBlendVehicle, two
 * unzipped FMI 2.0 Co-Simulation FMUs at their default parameters (the SSP's TableI.ssv
 * binds every parameter to its default; the vehicle's default schedule is the UDDS of
 * SystemStructure.ssd), coupled as python/regenblend_system's Gauss-Seidel master couples
 * them: at every communication point t_k = t0 + k h, k = 0 .. n, the five connections in the
 * order the FMUs' ModelStructure allows (the vehicle's speed and demands, which depend on no
 * input, then RegenBlend's torques, which depend on them: no step of delay), one fmi2GetReal
 * and one fmi2SetReal each; then, for k < n, fmi2DoStep of RegenBlend and of the vehicle
 * over [t_k, t_k + h] with their inputs held. fmi2Warning is counted per FMU, anything worse
 * stops the run. Built with gcc (dlopen of the linux64 libraries) and with mingw
 * (LoadLibrary of the win64 DLLs, run under wine) by tests/python/test_platforms_vehicle.py,
 * which compares the two and the Python master.
 *
 *   loop REGENBLEND_DIR VEHICLE_DIR --stop T [--step H] [--start T0]
 *
 * Prints the connections in their order, `digest`: FNV-1a 64 over the bits of every value
 * exchanged at every communication point, in connection order (as host.c's --digest), the
 * warnings per FMU and the final values, with their bits, of the exchanged values and of
 * Vehicle.distance and RegenBlend.energy.battery. The directories are absolute paths. */
#define _GNU_SOURCE
#define HOST_NAME "loop"
#include <math.h>

#include "fmi2.h"

typedef struct {
    const char *name; /* the SSD's component name */
    Fmi2Fmu fmu;
    fmi2Component c;
    long warnings;
} Component;

/* A connection: start component and output, end component and input. */
typedef struct {
    Component *from;
    const char *output;
    Component *to;
    const char *input;
    fmi2ValueReference out_vr, in_vr;
} Link;

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    (void)env;
    char text[2048];
    va_list ap;
    va_start(ap, message);
    vsnprintf(text, sizeof text, message, ap);
    va_end(ap);
    if (status >= fmi2Warning) fprintf(stderr, "[%s] %s (%d): %s\n", instance, category,
                                       (int)status, text);
}

static const fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};

/* Whether a call succeeded: fmi2OK, or fmi2Warning (counted). */
static int ok(Component *c, fmi2Status s) {
    if (s == fmi2Warning) c->warnings++;
    return s == fmi2OK || s == fmi2Warning;
}

static fmi2ValueReference vr_of(const Component *c, const char *name) {
    fmi2ValueReference vr = fmi2_vr(&c->fmu, name);
    if (vr == FMI2_NO_VR) die("%s has no variable %s", c->name, name);
    return vr;
}

static void start(Component *c, const char *name, const char *dir, double t0) {
    c->name = name;
    fmi2_load(&c->fmu, dir);
    c->c = c->fmu.api.Instantiate(name, fmi2CoSimulation, c->fmu.guid, c->fmu.resource_uri,
                                  &callbacks, fmi2False, fmi2False);
    if (!c->c) die("fmi2Instantiate of %s failed", name);
    if (!ok(c, c->fmu.api.SetupExperiment(c->c, fmi2False, 0.0, t0, fmi2False, 0.0)))
        die("%s: fmi2SetupExperiment failed", name);
}

static unsigned long long bits(double x) {
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    return (unsigned long long)u;
}

static double real(Component *c, const char *name) {
    fmi2ValueReference vr = vr_of(c, name);
    double x;
    if (!ok(c, c->fmu.api.GetReal(c->c, &vr, 1, &x))) die("reading %s.%s failed", c->name, name);
    return x;
}

int main(int argc, char **argv) {
    if (argc < 3) {
        fprintf(stderr, "usage: %s REGENBLEND_DIR VEHICLE_DIR --stop T [--step H] [--start T0]\n",
                argv[0]);
        return 2;
    }
    double h = 0.1, t0 = 0.0, stop = -1.0;
    for (int i = 3; i < argc; i++) {
        if (!strcmp(argv[i], "--step") && i + 1 < argc) h = atof(argv[++i]);
        else if (!strcmp(argv[i], "--stop") && i + 1 < argc) stop = atof(argv[++i]);
        else if (!strcmp(argv[i], "--start") && i + 1 < argc) t0 = atof(argv[++i]);
        else die("unknown argument %s", argv[i]);
    }
    if (!(h > 0) || !(stop > t0)) die("--step must be positive and --stop after --start");
    /* The SSD's element order, which is the order the master steps them in. */
    static Component rb, vehicle;
    start(&rb, "RegenBlend", argv[1], t0);
    start(&vehicle, "Vehicle", argv[2], t0);
    Component *components[2] = {&rb, &vehicle};
    /* The master's order (Master._order): outputs without direct feedthrough first. */
    Link links[5] = {
        {&vehicle, "coupling.speed", &rb, "speed", 0, 0},
        {&vehicle, "drive_demand", &rb, "drive_demand", 0, 0},
        {&vehicle, "brake_demand", &rb, "brake_demand", 0, 0},
        {&rb, "machine.torque", &vehicle, "machine.torque", 0, 0},
        {&rb, "friction.torque_at_wheels", &vehicle, "friction.torque_at_wheels", 0, 0},
    };
    const size_t n_links = sizeof links / sizeof links[0];
    for (size_t i = 0; i < n_links; i++) {
        links[i].out_vr = vr_of(links[i].from, links[i].output);
        links[i].in_vr = vr_of(links[i].to, links[i].input);
        printf("link %s.%s -> %s.%s\n", links[i].from->name, links[i].output, links[i].to->name,
               links[i].input);
    }
    for (int i = 0; i < 2; i++)
        if (!ok(components[i], components[i]->fmu.api.EnterInitializationMode(components[i]->c)))
            die("%s: fmi2EnterInitializationMode failed", components[i]->name);
    for (int i = 0; i < 2; i++)
        if (!ok(components[i], components[i]->fmu.api.ExitInitializationMode(components[i]->c)))
            die("%s: fmi2ExitInitializationMode failed", components[i]->name);

    long n = lround((stop - t0) / h);
    uint64_t digest = 0xcbf29ce484222325ull;
    double value = 0.0;
    for (long k = 0; k <= n; k++) {
        double t = t0 + (double)k * h;
        for (size_t i = 0; i < n_links; i++) {
            Link *l = &links[i];
            if (!ok(l->from, l->from->fmu.api.GetReal(l->from->c, &l->out_vr, 1, &value)) ||
                !ok(l->to, l->to->fmu.api.SetReal(l->to->c, &l->in_vr, 1, &value)))
                die("t = %.17g s: passing %s -> %s failed", t, l->from->name, l->to->name);
            uint64_t u = bits(value);
            for (int b = 0; b < 8; b++) digest = (digest ^ ((u >> (8 * b)) & 0xff)) * 0x100000001b3ull;
        }
        if (k == n) break;
        for (int i = 0; i < 2; i++)
            if (!ok(components[i], components[i]->fmu.api.DoStep(components[i]->c, t, h, fmi2True)))
                die("t = %.17g s: %s.fmi2DoStep failed", t, components[i]->name);
    }
    printf("digest: %ld steps of %g s, %zu values exchanged per point, fnv1a64 %016llx\n", n, h,
           n_links, (unsigned long long)digest);
    for (int i = 0; i < 2; i++) printf("warnings %s %ld\n", components[i]->name, components[i]->warnings);
    for (size_t i = 0; i < n_links; i++) {
        double x = real(links[i].from, links[i].output);
        printf("final %s.%s = %.17g (bits %016llx)\n", links[i].from->name, links[i].output, x,
               bits(x));
    }
    const struct { Component *c; const char *name; } finals[2] = {
        {&vehicle, "distance"}, {&rb, "energy.battery"}};
    for (int i = 0; i < 2; i++) {
        double x = real(finals[i].c, finals[i].name);
        printf("final %s.%s = %.17g (bits %016llx)\n", finals[i].c->name, finals[i].name, x,
               bits(x));
    }
    for (int i = 0; i < 2; i++) {
        if (!ok(components[i], components[i]->fmu.api.Terminate(components[i]->c)))
            die("%s: fmi2Terminate failed", components[i]->name);
        components[i]->fmu.api.FreeInstance(components[i]->c);
        fmi2_unload(&components[i]->fmu);
    }
    return 0;
}

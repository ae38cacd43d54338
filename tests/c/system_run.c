/* RegenBlendSystem.fmu's closed loop in one DoStep, from C: loads the library of the unzipped
 * FMU for this platform (dlopen, or LoadLibrary when built with mingw; fmi2.h), instantiates
 * it with the resource URI of the unzipped archive at its start values (the UDDS), and makes
 * ONE DoStep from 0 over STOP seconds, then reads the Real output of value reference VR.
 * With --fmi3 the FMU is FMI 3.0 (binaries/<arch>-<os>, the resource path a native path):
 * the same calls through fmi3InstantiateCoSimulation, fmi3DoStep and fmi3GetFloat64. Built
 * with gcc (linux64), mingw (win64, run under wine) and gcc-aarch64-linux-gnu (run under
 * qemu-user) by tests/python/test_platforms_system.py, which compares the figures bit for bit.
 *
 *   system_run FMU_DIR VR STOP [--fmi3]
 *
 * Prints `value = %.17g (bits %016llx)`. FMU_DIR is an absolute path. C99. */
#define _GNU_SOURCE
#define HOST_NAME "system_run"
#include <stdbool.h>

#include "fmi2.h"

static void logger2(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                    fmi2String category, fmi2String message, ...) {
    (void)env;
    char text[2048];
    va_list ap;
    va_start(ap, message);
    vsnprintf(text, sizeof text, message, ap);
    va_end(ap);
    fprintf(stderr, "[%s] %s (%d): %s\n", instance, category, (int)status, text);
}

static double run_fmi2(const char *dir, fmi2ValueReference vr, double stop) {
    static const fmi2CallbackFunctions callbacks = {logger2, calloc, free, NULL, NULL};
    Fmi2Fmu f;
    fmi2_load(&f, dir);
    fmi2Component c = f.api.Instantiate("system", fmi2CoSimulation, f.guid, f.resource_uri,
                                        &callbacks, fmi2False, fmi2False);
    if (!c) die("fmi2Instantiate failed");
    double value = 0.0;
    if (f.api.SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK ||
        f.api.EnterInitializationMode(c) != fmi2OK || f.api.ExitInitializationMode(c) != fmi2OK)
        die("fmi2 initialization failed");
    if (f.api.DoStep(c, 0.0, stop, fmi2True) != fmi2OK) die("fmi2DoStep failed");
    if (f.api.GetReal(c, &vr, 1, &value) != fmi2OK) die("fmi2GetReal failed");
    if (f.api.Terminate(c) != fmi2OK) die("fmi2Terminate failed");
    f.api.FreeInstance(c);
    fmi2_unload(&f);
    return value;
}

/* FMI 3.0: the few functions this run calls, from the standard's fmi3FunctionTypes.h. */
typedef void (*Log3)(void *, int, const char *, const char *);
typedef void *(*Instantiate3)(const char *, const char *, const char *, bool, bool, bool, bool,
                              const unsigned int[], size_t, void *, Log3, void *);
typedef int (*Init3)(void *, bool, double, double, bool, double);
typedef int (*Call3)(void *);
typedef int (*DoStep3)(void *, double, double, bool, bool *, bool *, bool *, double *);
typedef int (*GetFloat64_3)(void *, const unsigned int[], size_t, double[], size_t);
typedef void (*Free3)(void *);

static void logger3(void *env, int status, const char *category, const char *message) {
    (void)env;
    fprintf(stderr, "[fmi3] %s (%d): %s\n", category, status, message);
}

#if defined(__aarch64__)
#define ARCH3 "aarch64"
#else
#define ARCH3 "x86_64"
#endif
#if defined(_WIN32)
#define TUPLE3 ARCH3 "-windows"
#define SEP "\\"
#elif defined(__APPLE__)
#define TUPLE3 ARCH3 "-darwin"
#define SEP "/"
#else
#define TUPLE3 ARCH3 "-linux"
#define SEP "/"
#endif

static void *bind3(Library l, const char *name) {
    void *p = library_symbol(l, name);
    if (!p) die("the library does not export %s", name);
    return p;
}

static double run_fmi3(const char *dir, unsigned int vr, double stop) {
    char path[4096], token[128], identifier[128], resources[4200];
    snprintf(path, sizeof path, "%s" SEP "modelDescription.xml", dir);
    char *xml = read_file(path);
    const char *root = strstr(xml, "<fmiModelDescription");
    const char *cs = strstr(xml, "<CoSimulation");
    if (!root || !attribute(root, "instantiationToken", token, sizeof token) || !cs ||
        !attribute(cs, "modelIdentifier", identifier, sizeof identifier))
        die("%s is no FMI 3.0 Co-Simulation description", path);
    snprintf(resources, sizeof resources, "%s" SEP "resources" SEP, dir);
    snprintf(path, sizeof path, "%s" SEP "binaries" SEP TUPLE3 SEP "%s" LIBRARY_SUFFIX, dir,
             identifier);
    Library l = open_library(path);
    if (!l) die("loading %s: %s", path, library_error());
    Instantiate3 instantiate;
    Init3 enter_init;
    Call3 exit_init, terminate;
    DoStep3 do_step;
    GetFloat64_3 get_float64;
    Free3 free_instance;
    *(void **)&instantiate = bind3(l, "fmi3InstantiateCoSimulation");
    *(void **)&enter_init = bind3(l, "fmi3EnterInitializationMode");
    *(void **)&exit_init = bind3(l, "fmi3ExitInitializationMode");
    *(void **)&terminate = bind3(l, "fmi3Terminate");
    *(void **)&do_step = bind3(l, "fmi3DoStep");
    *(void **)&get_float64 = bind3(l, "fmi3GetFloat64");
    *(void **)&free_instance = bind3(l, "fmi3FreeInstance");
    void *c = instantiate("system", token, resources, false, false, false, false, NULL, 0, NULL,
                          logger3, NULL);
    if (!c) die("fmi3InstantiateCoSimulation failed");
    if (enter_init(c, false, 0.0, 0.0, false, 0.0) != 0 || exit_init(c) != 0)
        die("fmi3 initialization failed");
    bool event = false, terminated = false, early = false;
    double last = 0.0, value = 0.0;
    if (do_step(c, 0.0, stop, true, &event, &terminated, &early, &last) != 0 || early)
        die("fmi3DoStep failed");
    if (get_float64(c, &vr, 1, &value, 1) != 0) die("fmi3GetFloat64 failed");
    if (terminate(c) != 0) die("fmi3Terminate failed");
    free_instance(c);
    close_library(l);
    free(xml);
    return value;
}

int main(int argc, char **argv) {
    if (argc < 4 || argc > 5 || (argc == 5 && strcmp(argv[4], "--fmi3"))) {
        fprintf(stderr, "usage: %s FMU_DIR VR STOP [--fmi3]\n", argv[0]);
        return 2;
    }
    unsigned int vr = (unsigned int)strtoul(argv[2], NULL, 10);
    double stop = atof(argv[3]);
    double value = argc == 5 ? run_fmi3(argv[1], vr, stop) : run_fmi2(argv[1], vr, stop);
    uint64_t u;
    memcpy(&u, &value, sizeof u);
    printf("value = %.17g (bits %016llx)\n", value, (unsigned long long)u);
    return 0;
}

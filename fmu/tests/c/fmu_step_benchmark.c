/*
 * Step benchmark of the PollSchumann FMU, as a bare C master drives it: fmi2SetReal of
 * the 9 inputs, then fmi2DoStep of 1 s, in a loop. Prints the thread CPU time per step
 * (best of 5 runs). Not a test: the figure depends on the machine (fmu/README.md records
 * it with the CPU); callgrind gives the machine-independent instruction count:
 *   valgrind --tool=callgrind fmu_step_benchmark DIR 20000
 *
 * Usage: fmu_step_benchmark UNPACKED_FMU_DIR [STEPS [LOGGING_ON [VARY_MACH]]]
 * LOGGING_ON (0/1, default 1) is passed to fmi2Instantiate, as FMI tools do.
 * VARY_MACH (0/1, default 1): 1 changes the Mach number at every step (no step can
 * reuse the last one's state), 0 sets the same inputs every step (a held cruise).
 */
#define _POSIX_C_SOURCE 200809L
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef void *fmi2Component;
typedef unsigned int fmi2ValueReference;
typedef int fmi2Status;
typedef void (*fmi2CallbackLogger)(void *, const char *, fmi2Status, const char *,
                                   const char *, ...);
typedef struct {
    fmi2CallbackLogger logger;
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, fmi2Status);
    void *componentEnvironment;
} fmi2CallbackFunctions;
typedef fmi2Component (*InstantiateFn)(const char *, int, const char *, const char *,
                                       const fmi2CallbackFunctions *, int, int);
typedef void (*FreeInstanceFn)(fmi2Component);
typedef fmi2Status (*ComponentFn)(fmi2Component);
typedef fmi2Status (*SetupExperimentFn)(fmi2Component, int, double, double, int, double);
typedef fmi2Status (*SetRealFn)(fmi2Component, const fmi2ValueReference[], size_t,
                                const double[]);
typedef fmi2Status (*DoStepFn)(fmi2Component, double, double, int);

/* Counts the messages so that a chatty FMU costs what it costs in a real master. */
static unsigned long messages;
static void logger(void *env, const char *name, fmi2Status status, const char *category,
                   const char *message, ...) {
    (void)env, (void)name, (void)category;
    if (status >= 2) fprintf(stderr, "%s\n", message);
    messages++;
}

/* The value of attribute `attr` of the ScalarVariable named `name` in the XML text. */
static long attribute_of(const char *xml, const char *name, const char *attr) {
    char key[128];
    snprintf(key, sizeof key, "<ScalarVariable name=\"%s\"", name);
    const char *p = strstr(xml, key);
    if (!p) return -1;
    snprintf(key, sizeof key, "%s=\"", attr);
    p = strstr(p, key);
    return p ? strtol(p + strlen(key), NULL, 10) : -1;
}

static double thread_seconds(void) {
    struct timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv) {
    if (argc < 2) {
        fprintf(stderr, "usage: %s UNPACKED_FMU_DIR [STEPS [LOGGING_ON [VARY_MACH]]]\n",
                argv[0]);
        return 2;
    }
    long steps = argc > 2 ? atol(argv[2]) : 50000; /* 14 h: well within the fuel */
    int logging_on = argc > 3 ? atoi(argv[3]) : 1;
    int vary_mach = argc > 4 ? atoi(argv[4]) : 1;
    char path[4096];
    snprintf(path, sizeof path, "%s/modelDescription.xml", argv[1]);
    FILE *f = fopen(path, "rb");
    if (!f) {
        perror(path);
        return 1;
    }
    static char xml[1 << 20];
    size_t n = fread(xml, 1, sizeof xml - 1, f);
    fclose(f);
    xml[n] = '\0';
    char guid[64] = {0};
    const char *g = strstr(xml, "guid=\"");
    if (g) sscanf(g + 6, "%63[^\"]", guid);

    static const char *inputs[] = {"mach",     "flight_level",       "isa_deviation",
                                   "air_temperature", "rate_of_climb", "true_airspeed_rate",
                                   "tailwind", "tailwind_rate",      "latitude"};
    enum { N_INPUTS = sizeof inputs / sizeof inputs[0] };
    fmi2ValueReference vr[N_INPUTS];
    for (int i = 0; i < N_INPUTS; i++) {
        long v = attribute_of(xml, inputs[i], "valueReference");
        if (v < 0) {
            fprintf(stderr, "no variable %s\n", inputs[i]);
            return 1;
        }
        vr[i] = (fmi2ValueReference)v;
    }
    snprintf(path, sizeof path, "%s/binaries/linux64/PollSchumann.so", argv[1]);
    void *lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "dlopen: %s\n", dlerror());
        return 1;
    }
#define LOAD(type, name) type name = (type)(size_t)dlsym(lib, #name)
    LOAD(InstantiateFn, fmi2Instantiate);
    LOAD(FreeInstanceFn, fmi2FreeInstance);
    LOAD(SetupExperimentFn, fmi2SetupExperiment);
    LOAD(ComponentFn, fmi2EnterInitializationMode);
    LOAD(ComponentFn, fmi2ExitInitializationMode);
    LOAD(SetRealFn, fmi2SetReal);
    LOAD(DoStepFn, fmi2DoStep);
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    /* A cruise at FL350 (ISA, 45 deg N) with a small Mach variation from step to step. */
    double u[N_INPUTS] = {0.78, 350.0, 0.0, 230.0, 0.0, 0.0, 0.0, 0.0, 45.0};
    double best = 1e300;
    for (int run = 0; run < 5; run++) {
        fmi2Component c =
            fmi2Instantiate("bench", 1, guid, "", &cb, 0, logging_on);
        if (!c || fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) ||
            fmi2EnterInitializationMode(c) || fmi2ExitInitializationMode(c)) {
            fprintf(stderr, "initialisation failed\n");
            return 1;
        }
        double t = 0.0, t0 = thread_seconds();
        for (long k = 0; k < steps; k++) {
            if (vary_mach) u[0] = 0.78 + 1e-3 * (double)(k & 7);
            if (fmi2SetReal(c, vr, N_INPUTS, u) != 0 || fmi2DoStep(c, t, 1.0, 1) != 0) {
                fprintf(stderr, "step %ld failed\n", k);
                return 1;
            }
            t += 1.0;
        }
        double per_step = (thread_seconds() - t0) / (double)steps;
        if (per_step < best) best = per_step;
        fmi2FreeInstance(c);
    }
    printf("%.0f ns per fmi2SetReal(9 inputs) + fmi2DoStep(1 s), best of 5 x %ld steps "
           "(loggingOn = %d, %s, %lu log messages)\n",
           best * 1e9, steps, logging_on, vary_mach ? "Mach varied" : "inputs held", messages);
    dlclose(lib);
    return 0;
}

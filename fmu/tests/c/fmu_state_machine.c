/*
 * Drives the PollSchumann FMU's binary directly, as a C co-simulation master does:
 * dlopen binaries/linux64/PollSchumann.so of an unpacked FMU, look up all 34 FMI 2.0
 * Co-Simulation functions, and run the state machine including wrong-state calls, bad
 * value references, NULL arrays, invalid values, a discarded step, FMU state
 * save/restore/serialisation and two independent instances.
 *
 * Usage: fmu_state_machine UNPACKED_FMU_DIR [CYCLES]
 * The GUID and value references are read from the directory's modelDescription.xml.
 * At the end the library is unloaded, then loaded, instantiated, stepped, freed and
 * unloaded CYCLES times (default 100): under valgrind (CTest runs it so, without
 * suppressions) nothing may be lost, since a tool that sweeps over FMUs does that.
 * Prints one line per failed check and "N passed, N failed" at the end; exit status 0
 * only when nothing failed.
 */
#define _POSIX_C_SOURCE 200809L
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The FMI 2.0 types (fmi2TypesPlatform.h, "default" platform), declared here. */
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
typedef enum {
    fmi2DoStepStatus,
    fmi2PendingStatus,
    fmi2LastSuccessfulTime,
    fmi2Terminated
} fmi2StatusKind;
typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status,
                                   fmi2String, fmi2String, ...);
typedef struct {
    fmi2CallbackLogger logger;
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(fmi2ComponentEnvironment, fmi2Status);
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

/* Function pointer types of the calls used below. */
typedef const char *(*GetStringFn)(void);
typedef fmi2Component (*InstantiateFn)(fmi2String, fmi2Type, fmi2String, fmi2String,
                                       const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
typedef void (*FreeInstanceFn)(fmi2Component);
typedef fmi2Status (*ComponentFn)(fmi2Component);
typedef fmi2Status (*SetDebugLoggingFn)(fmi2Component, fmi2Boolean, size_t, const fmi2String[]);
typedef fmi2Status (*SetupExperimentFn)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real,
                                        fmi2Boolean, fmi2Real);
typedef fmi2Status (*GetRealFn)(fmi2Component, const fmi2ValueReference[], size_t, fmi2Real[]);
typedef fmi2Status (*SetRealFn)(fmi2Component, const fmi2ValueReference[], size_t,
                                const fmi2Real[]);
typedef fmi2Status (*SetIntegerFn)(fmi2Component, const fmi2ValueReference[], size_t,
                                   const fmi2Integer[]);
typedef fmi2Status (*GetIntegerFn)(fmi2Component, const fmi2ValueReference[], size_t,
                                   fmi2Integer[]);
typedef fmi2Status (*GetBooleanFn)(fmi2Component, const fmi2ValueReference[], size_t,
                                   fmi2Boolean[]);
typedef fmi2Status (*GetStringValFn)(fmi2Component, const fmi2ValueReference[], size_t,
                                     fmi2String[]);
typedef fmi2Status (*SetStringFn)(fmi2Component, const fmi2ValueReference[], size_t,
                                  const fmi2String[]);
typedef fmi2Status (*GetStateFn)(fmi2Component, fmi2FMUstate *);
typedef fmi2Status (*SetStateFn)(fmi2Component, fmi2FMUstate);
typedef fmi2Status (*StateSizeFn)(fmi2Component, fmi2FMUstate, size_t *);
typedef fmi2Status (*SerializeFn)(fmi2Component, fmi2FMUstate, fmi2Byte[], size_t);
typedef fmi2Status (*DeSerializeFn)(fmi2Component, const fmi2Byte[], size_t, fmi2FMUstate *);
typedef fmi2Status (*DoStepFn)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
typedef fmi2Status (*SetInputDerivativesFn)(fmi2Component, const fmi2ValueReference[], size_t,
                                            const fmi2Integer[], const fmi2Real[]);
typedef fmi2Status (*GetStatusFn)(fmi2Component, fmi2StatusKind, fmi2Status *);
typedef fmi2Status (*GetRealStatusFn)(fmi2Component, fmi2StatusKind, fmi2Real *);
typedef fmi2Status (*GetBooleanStatusFn)(fmi2Component, fmi2StatusKind, fmi2Boolean *);

/* All 34 functions of FMI 2.0 Co-Simulation, in the standard's order. */
static const char *const FUNCTIONS[34] = {
    "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Instantiate",
    "fmi2FreeInstance", "fmi2SetupExperiment", "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset", "fmi2GetReal",
    "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal", "fmi2SetInteger",
    "fmi2SetBoolean", "fmi2SetString", "fmi2GetFMUstate", "fmi2SetFMUstate",
    "fmi2FreeFMUstate", "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate", "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives", "fmi2DoStep",
    "fmi2CancelStep", "fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus", "fmi2GetStringStatus"};

static struct {
    GetStringFn getTypesPlatform, getVersion;
    SetDebugLoggingFn setDebugLogging;
    InstantiateFn instantiate;
    FreeInstanceFn freeInstance;
    SetupExperimentFn setupExperiment;
    ComponentFn enterInit, exitInit, terminate, reset, cancelStep;
    GetRealFn getReal;
    GetIntegerFn getInteger;
    GetBooleanFn getBoolean;
    GetStringValFn getString;
    SetRealFn setReal;
    SetIntegerFn setInteger;
    SetStringFn setString;
    GetStateFn getState;
    SetStateFn setState;
    GetStateFn freeState;
    StateSizeFn stateSize;
    SerializeFn serialize;
    DeSerializeFn deserialize;
    DoStepFn doStep;
    SetInputDerivativesFn setInputDerivatives;
    GetStatusFn getStatus;
    GetRealStatusFn getRealStatus;
    GetBooleanStatusFn getBooleanStatus;
} fmi;

/* ---- checks ------------------------------------------------------------------- */

static int passed, failed;

#define CHECK(cond)                                                                   \
    do {                                                                              \
        if (cond) {                                                                   \
            passed++;                                                                 \
        } else {                                                                      \
            failed++;                                                                 \
            printf("FAILED %s:%d: %s (last log: [%d] %s)\n", __FILE__, __LINE__, #cond, \
                   last_status, last_message);                                        \
        }                                                                             \
    } while (0)

/* ---- logger: a real variadic C logger, formatting like any master ------------- */

static char last_message[4096];
static char last_category[64];
static int last_status = -1;
static int log_calls;

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    va_list args;
    (void)env;
    (void)instance;
    va_start(args, message);
    vsnprintf(last_message, sizeof last_message, message, args);
    va_end(args);
    snprintf(last_category, sizeof last_category, "%s", category ? category : "");
    last_status = (int)status;
    log_calls++;
}

static void clear_log(void) {
    last_message[0] = '\0';
    last_category[0] = '\0';
    last_status = -1;
}

static int logged(fmi2Status status, const char *text) {
    return last_status == (int)status && strstr(last_message, text) != NULL;
}

/* ---- modelDescription.xml ------------------------------------------------------ */

static char *xml;
static char guid[128];

static char *read_file(const char *path) {
    FILE *f = fopen(path, "rb");
    char *buf;
    long n;
    if (!f) return NULL;
    if (fseek(f, 0, SEEK_END) != 0 || (n = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0) {
        fclose(f);
        return NULL;
    }
    buf = malloc((size_t)n + 1);
    if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) {
        free(buf);
        buf = NULL;
    }
    if (buf) buf[n] = '\0';
    fclose(f);
    return buf;
}

/* Value reference of a variable (the generator writes name= before valueReference=). */
static fmi2ValueReference vr_of(const char *name) {
    char pattern[160];
    const char *p;
    snprintf(pattern, sizeof pattern, "name=\"%s\" valueReference=\"", name);
    p = strstr(xml, pattern);
    if (!p) {
        printf("variable %s not in modelDescription.xml\n", name);
        exit(2);
    }
    return (fmi2ValueReference)strtoul(p + strlen(pattern), NULL, 10);
}

static double start_of(const char *name) {
    char pattern[160];
    const char *p, *s;
    snprintf(pattern, sizeof pattern, "name=\"%s\"", name);
    p = strstr(xml, pattern);
    s = p ? strstr(p, "start=\"") : NULL;
    return s ? strtod(s + 7, NULL) : NAN;
}

/* ---- helpers ------------------------------------------------------------------- */

static fmi2CallbackFunctions callbacks = {logger, NULL, NULL, NULL, NULL};

static fmi2Component instantiate(const char *name) {
    return fmi.instantiate(name, fmi2CoSimulation, guid, NULL, &callbacks, 0, 0);
}

static int initialise(fmi2Component c, double stop) {
    return fmi.setupExperiment(c, 0, 0.0, 0.0, stop > 0.0, stop) == fmi2OK &&
           fmi.enterInit(c) == fmi2OK && fmi.exitInit(c) == fmi2OK;
}

static double get1(fmi2Component c, fmi2ValueReference vr) {
    fmi2Real x = NAN;
    if (fmi.getReal(c, &vr, 1, &x) != fmi2OK) return NAN;
    return x;
}

static void *sym(void *lib, const char *name) {
    void *p = dlsym(lib, name);
    if (!p) printf("missing export %s\n", name);
    return p;
}

/* dlsym returns void*; ISO C has no conversion to function pointers, POSIX guarantees
 * the representation: copy the bytes. */
#define LOAD(field, name)                                      \
    do {                                                       \
        void *p_ = sym(lib, name);                             \
        if (!p_) return 0;                                     \
        memcpy(&fmi.field, &p_, sizeof fmi.field);             \
    } while (0)

static int load(void *lib) {
    int i, missing = 0;
    for (i = 0; i < 34; i++)
        if (!sym(lib, FUNCTIONS[i])) missing++;
    if (missing) return 0;
    LOAD(getTypesPlatform, "fmi2GetTypesPlatform");
    LOAD(getVersion, "fmi2GetVersion");
    LOAD(setDebugLogging, "fmi2SetDebugLogging");
    LOAD(instantiate, "fmi2Instantiate");
    LOAD(freeInstance, "fmi2FreeInstance");
    LOAD(setupExperiment, "fmi2SetupExperiment");
    LOAD(enterInit, "fmi2EnterInitializationMode");
    LOAD(exitInit, "fmi2ExitInitializationMode");
    LOAD(terminate, "fmi2Terminate");
    LOAD(reset, "fmi2Reset");
    LOAD(cancelStep, "fmi2CancelStep");
    LOAD(getReal, "fmi2GetReal");
    LOAD(getInteger, "fmi2GetInteger");
    LOAD(getBoolean, "fmi2GetBoolean");
    LOAD(getString, "fmi2GetString");
    LOAD(setReal, "fmi2SetReal");
    LOAD(setInteger, "fmi2SetInteger");
    LOAD(setString, "fmi2SetString");
    LOAD(getState, "fmi2GetFMUstate");
    LOAD(setState, "fmi2SetFMUstate");
    LOAD(freeState, "fmi2FreeFMUstate");
    LOAD(stateSize, "fmi2SerializedFMUstateSize");
    LOAD(serialize, "fmi2SerializeFMUstate");
    LOAD(deserialize, "fmi2DeSerializeFMUstate");
    LOAD(doStep, "fmi2DoStep");
    LOAD(setInputDerivatives, "fmi2SetRealInputDerivatives");
    LOAD(getStatus, "fmi2GetStatus");
    LOAD(getRealStatus, "fmi2GetRealStatus");
    LOAD(getBooleanStatus, "fmi2GetBooleanStatus");
    return 1;
}

/* ---- the tests ------------------------------------------------------------------ */

static fmi2ValueReference VR_MASS, VR_FUEL_BURNED, VR_FUEL_FLOW, VR_THRUST, VR_MACH,
    VR_TRUE_AIRSPEED, VR_RATE_OF_CLIMB, VR_INITIAL_MASS, VR_AIRCRAFT, VR_MODEL_STATUS, VR_FLIGHT_IDLE,
    VR_AIRCRAFT_ITEM;

static void test_instantiation(void) {
    fmi2Component c;
    CHECK(strcmp(fmi.getVersion(), "2.0") == 0);
    CHECK(strcmp(fmi.getTypesPlatform(), "default") == 0);
    clear_log();
    c = fmi.instantiate("x", fmi2CoSimulation, "{00000000-0000-0000-0000-000000000000}", NULL,
                        &callbacks, 0, 0);
    CHECK(c == NULL);
    CHECK(logged(fmi2Error, "GUID"));
    c = fmi.instantiate("x", fmi2ModelExchange, guid, NULL, &callbacks, 0, 0);
    CHECK(c == NULL);
    CHECK(logged(fmi2Error, "Co-Simulation"));
    CHECK(fmi.instantiate(NULL, fmi2CoSimulation, guid, NULL, &callbacks, 0, 0) == NULL);
    CHECK(fmi.instantiate("", fmi2CoSimulation, guid, NULL, &callbacks, 0, 0) == NULL);
    CHECK(fmi.instantiate("x", fmi2CoSimulation, NULL, NULL, &callbacks, 0, 0) == NULL);
    CHECK(fmi.instantiate("x", fmi2CoSimulation, guid, NULL, NULL, 0, 0) == NULL);
    fmi.freeInstance(NULL); /* a no-op */
    CHECK(fmi.doStep(NULL, 0.0, 1.0, 0) == fmi2Error);
}

static void test_wrong_state_calls(void) {
    fmi2Component c = instantiate("wrong-state");
    fmi2Real x;
    fmi2ValueReference vr = VR_THRUST;
    CHECK(c != NULL);
    clear_log();
    CHECK(fmi.doStep(c, 0.0, 1.0, 0) == fmi2Error);
    CHECK(logged(fmi2Error, "fmi2DoStep: illegal call sequence"));
    CHECK(strcmp(last_category, "logStatusError") == 0);
    /* The error state accepts no life-cycle call until Reset. */
    CHECK(fmi.enterInit(c) == fmi2Error);
    CHECK(fmi.reset(c) == fmi2OK);
    CHECK(fmi.getReal(c, &vr, 1, &x) == fmi2Error); /* no Get in Instantiated */
    CHECK(fmi.reset(c) == fmi2OK);
    CHECK(fmi.exitInit(c) == fmi2Error);
    CHECK(fmi.reset(c) == fmi2OK);
    CHECK(fmi.terminate(c) == fmi2Error);
    CHECK(fmi.reset(c) == fmi2OK);
    CHECK(initialise(c, 0.0));
    CHECK(fmi.setupExperiment(c, 0, 0.0, 0.0, 0, 0.0) == fmi2Error);
    CHECK(fmi.reset(c) == fmi2OK);
    CHECK(initialise(c, 0.0));
    CHECK(fmi.terminate(c) == fmi2OK);
    CHECK(fmi.terminate(c) == fmi2Error);
    CHECK(fmi.reset(c) == fmi2OK);
    CHECK(initialise(c, 0.0));
    CHECK(fmi.cancelStep(c) == fmi2Error);
    fmi.freeInstance(c);
}

static void test_bad_arguments(void) {
    fmi2Component c = instantiate("bad-arguments");
    fmi2ValueReference bad = 9999, mach = VR_MACH, both[2];
    fmi2Real x = 0.0, two[2];
    fmi2Integer i;
    fmi2String s = "B738";
    CHECK(initialise(c, 100.0));
    clear_log();
    CHECK(fmi.getReal(c, &bad, 1, &x) == fmi2Error);
    CHECK(logged(fmi2Error, "unknown value reference 9999"));
    CHECK(fmi.reset(c) == fmi2OK && initialise(c, 100.0));
    CHECK(fmi.getInteger(c, &mach, 1, &i) == fmi2Error); /* wrong type */
    CHECK(logged(fmi2Error, "'mach'"));
    CHECK(fmi.reset(c) == fmi2OK && initialise(c, 100.0));
    CHECK(fmi.getReal(c, NULL, 1, &x) == fmi2Error);
    CHECK(logged(fmi2Error, "NULL"));
    CHECK(fmi.reset(c) == fmi2OK && initialise(c, 100.0));
    CHECK(fmi.getReal(c, &mach, 1, NULL) == fmi2Error);
    CHECK(fmi.reset(c) == fmi2OK && initialise(c, 100.0));
    CHECK(fmi.getReal(c, NULL, 0, NULL) == fmi2OK); /* nvr = 0: nothing to do */
    x = NAN;
    CHECK(fmi.setReal(c, &mach, 1, &x) == fmi2Error);
    CHECK(logged(fmi2Error, "mach = NaN"));
    CHECK(fmi.reset(c) == fmi2OK && initialise(c, 100.0));
    /* Atomic: one bad element, nothing set. */
    both[0] = VR_MACH;
    both[1] = VR_RATE_OF_CLIMB;
    two[0] = 0.5;
    two[1] = 500.0;
    CHECK(fmi.setReal(c, both, 2, two) == fmi2Error);
    CHECK(logged(fmi2Error, "rate_of_climb = 500"));
    CHECK(fmi.reset(c) == fmi2OK && initialise(c, 100.0));
    CHECK(get1(c, VR_MACH) == start_of("mach"));
    x = 60000.0;
    CHECK(fmi.setReal(c, &VR_INITIAL_MASS, 1, &x) == fmi2Error); /* fixed after init */
    CHECK(logged(fmi2Error, "fixed parameter"));
    CHECK(fmi.reset(c) == fmi2OK && initialise(c, 100.0));
    CHECK(fmi.setReal(c, &VR_THRUST, 1, &x) == fmi2Error); /* an output */
    CHECK(fmi.reset(c) == fmi2OK && initialise(c, 100.0));
    CHECK(fmi.setString(c, &VR_AIRCRAFT, 1, &s) == fmi2Error);
    CHECK(fmi.reset(c) == fmi2OK && initialise(c, 100.0));
    CHECK(fmi.doStep(c, 0.0, 0.0, 0) == fmi2Error);
    CHECK(logged(fmi2Error, "communicationStepSize"));
    CHECK(fmi.reset(c) == fmi2OK && initialise(c, 100.0));
    CHECK(fmi.doStep(c, 0.0, -1.0, 0) == fmi2Error);
    CHECK(fmi.reset(c) == fmi2OK && initialise(c, 100.0));
    CHECK(fmi.doStep(c, 0.0, NAN, 0) == fmi2Error);
    CHECK(fmi.reset(c) == fmi2OK && initialise(c, 100.0));
    CHECK(fmi.doStep(c, 1.0, 1.0, 0) == fmi2Error);
    CHECK(logged(fmi2Error, "currentCommunicationPoint"));
    CHECK(fmi.reset(c) == fmi2OK && initialise(c, 100.0));
    CHECK(fmi.doStep(c, 0.0, 101.0, 0) == fmi2Error);
    CHECK(logged(fmi2Error, "stopTime"));
    CHECK(fmi.reset(c) == fmi2OK);
    /* Unknown aircraft; a '%' in it must reach the log as text, not as a format. */
    s = "A%s%n%d";
    CHECK(fmi.setString(c, &VR_AIRCRAFT, 1, &s) == fmi2Error);
    CHECK(logged(fmi2Error, "unknown aircraft type 'A%s%n%d'"));
    CHECK(fmi.reset(c) == fmi2OK);
    {
        fmi2String unknown = "logNothing";
        CHECK(fmi.setDebugLogging(c, 1, 1, &unknown) == fmi2Error);
        CHECK(logged(fmi2Error, "unknown log category"));
    }
    fmi.freeInstance(c);
}

/* canInterpolateInputs: a Mach slope over one step gives the outputs of the Mach at the
 * step's end (TAS ∝ Mach at a fixed flight level); only order 1 of inputs is taken. */
static void test_input_derivatives(void) {
    fmi2Component c = instantiate("input-derivatives");
    fmi2ValueReference vr = VR_MACH;
    fmi2Integer order = 1;
    fmi2Real slope = 0.01 / 100.0, mach0 = start_of("mach"), tas0, tas1;
    CHECK(c != NULL && initialise(c, 1000.0));
    tas0 = get1(c, VR_TRUE_AIRSPEED);
    CHECK(fmi.setInputDerivatives(c, &vr, 1, &order, &slope) == fmi2OK);
    CHECK(fmi.doStep(c, 0.0, 100.0, 1) == fmi2OK);
    tas1 = get1(c, VR_TRUE_AIRSPEED);
    CHECK(fabs(tas1 / tas0 - (mach0 + 0.01) / mach0) < 1e-12);
    CHECK(get1(c, VR_MACH) == mach0); /* the input keeps the value set */
    /* The slope held for that step only: the next step holds the set Mach again. */
    CHECK(fmi.doStep(c, 100.0, 100.0, 1) == fmi2OK);
    CHECK(fabs(get1(c, VR_TRUE_AIRSPEED) / tas0 - 1.0) < 1e-12);
    order = 2;
    clear_log();
    CHECK(fmi.setInputDerivatives(c, &vr, 1, &order, &slope) == fmi2Error);
    CHECK(logged(fmi2Error, "order 2"));
    CHECK(fmi.reset(c) == fmi2OK && initialise(c, 1000.0));
    order = 1;
    CHECK(fmi.setInputDerivatives(c, &VR_THRUST, 1, &order, &slope) == fmi2Error);
    CHECK(logged(fmi2Error, "not an input"));
    CHECK(fmi.reset(c) == fmi2OK && initialise(c, 1000.0));
    CHECK(fmi.setInputDerivatives(c, &vr, 1, NULL, &slope) == fmi2Error);
    CHECK(fmi.reset(c) == fmi2OK);
    CHECK(fmi.setInputDerivatives(c, &vr, 1, &order, &slope) == fmi2Error); /* Instantiated */
    fmi.freeInstance(c);
}

static void test_stepping_and_mass(void) {
    fmi2Component c = instantiate("stepping");
    double m0 = start_of("initial_mass"), m, burned, flow0, t;
    int k;
    fmi2Boolean b = -1;
    fmi2Status st = fmi2OK;
    CHECK(c != NULL && initialise(c, 3600.0));
    flow0 = get1(c, VR_FUEL_FLOW);
    CHECK(flow0 > 0.5 && flow0 < 0.8); /* A320 cruise, FL350 M0.78: 0.6-0.75 kg/s */
    for (k = 0, t = 0.0; k < 60; k++, t += 60.0) CHECK(fmi.doStep(c, t, 60.0, 1) == fmi2OK);
    m = get1(c, VR_MASS);
    burned = get1(c, VR_FUEL_BURNED);
    CHECK(fabs(m + burned - m0) < 1e-8);
    /* The fuel flow falls with the mass: the burn lies between the end and start rates. */
    CHECK(burned > 3600.0 * get1(c, VR_FUEL_FLOW) && burned < 3600.0 * flow0);
    CHECK(fmi.getBooleanStatus(c, fmi2Terminated, &b) == fmi2OK && b == 0);
    CHECK(fmi.getStatus(c, fmi2DoStepStatus, &st) == fmi2Discard);
    CHECK(fmi.terminate(c) == fmi2OK);
    CHECK(get1(c, VR_MASS) == m); /* readable after Terminate */
    fmi.freeInstance(c);
}

static void test_discarded_step(void) {
    fmi2Component c = instantiate("discard");
    fmi2ValueReference vr[2];
    fmi2Real x[2], t = -1.0;
    fmi2Boolean terminated = 0;
    fmi2Integer status = 0;
    CHECK(initialise(c, 0.0));
    CHECK(fmi.doStep(c, 0.0, 10.0, 0) == fmi2OK);
    /* Mach 0.3 at FL350 is ~89 m/s: a 60 m/s climb is a 42 degree climb angle. */
    vr[0] = VR_MACH;
    vr[1] = VR_RATE_OF_CLIMB;
    x[0] = 0.3;
    x[1] = 60.0;
    CHECK(fmi.setReal(c, vr, 2, x) == fmi2OK);
    CHECK(fmi.doStep(c, 10.0, 10.0, 0) == fmi2Discard);
    CHECK(logged(fmi2Discard, "rate_of_climb"));
    CHECK(fmi.getBooleanStatus(c, fmi2Terminated, &terminated) == fmi2OK && terminated == 1);
    CHECK(fmi.getRealStatus(c, fmi2LastSuccessfulTime, &t) == fmi2OK && t == 10.0);
    CHECK(fmi.getInteger(c, &VR_MODEL_STATUS, 1, &status) == fmi2OK && status == -1);
    CHECK(fmi.doStep(c, 10.0, 10.0, 0) == fmi2Error);
    CHECK(fmi.reset(c) == fmi2OK && initialise(c, 0.0));
    CHECK(fmi.doStep(c, 0.0, 10.0, 0) == fmi2OK);
    CHECK(fmi.setReal(c, vr, 2, x) == fmi2OK);
    CHECK(fmi.doStep(c, 10.0, 10.0, 0) == fmi2Discard);
    CHECK(fmi.terminate(c) == fmi2OK); /* allowed from stepFailed */
    fmi.freeInstance(c);
}

static void test_fmu_state(void) {
    fmi2Component c = instantiate("state");
    fmi2FMUstate state = NULL, copy = NULL;
    double a[5], b[5];
    size_t size = 0;
    fmi2Byte *bytes;
    int k;
    CHECK(initialise(c, 0.0));
    CHECK(fmi.doStep(c, 0.0, 60.0, 0) == fmi2OK);
    CHECK(fmi.getState(c, &state) == fmi2OK && state != NULL);
    for (k = 0; k < 5; k++) {
        fmi.doStep(c, 60.0 * (k + 1), 60.0, 0);
        a[k] = get1(c, VR_MASS);
    }
    CHECK(fmi.setState(c, state) == fmi2OK);
    for (k = 0; k < 5; k++) {
        fmi.doStep(c, 60.0 * (k + 1), 60.0, 0);
        b[k] = get1(c, VR_MASS);
    }
    CHECK(memcmp(a, b, sizeof a) == 0);
    CHECK(fmi.stateSize(c, state, &size) == fmi2OK && size > 0);
    bytes = malloc(size);
    CHECK(fmi.serialize(c, state, bytes, size) == fmi2OK);
    CHECK(fmi.serialize(c, state, bytes, size - 1) == fmi2Error);
    CHECK(fmi.reset(c) == fmi2OK);
    CHECK(fmi.deserialize(c, bytes, size, &copy) == fmi2OK && copy != NULL);
    CHECK(fmi.setState(c, copy) == fmi2OK);
    fmi.doStep(c, 60.0, 60.0, 0);
    CHECK(get1(c, VR_MASS) == a[0]);
    bytes[0] ^= 0x5A;
    {
        fmi2FMUstate junk = NULL;
        CHECK(fmi.deserialize(c, bytes, size, &junk) == fmi2Error && junk == NULL);
    }
    CHECK(fmi.reset(c) == fmi2OK);
    CHECK(fmi.freeState(c, &state) == fmi2OK && state == NULL);
    CHECK(fmi.freeState(c, &copy) == fmi2OK && copy == NULL);
    CHECK(fmi.freeState(c, &copy) == fmi2OK); /* NULL: a no-op */
    free(bytes);
    fmi.freeInstance(c);
}

static void test_independent_instances(void) {
    fmi2Component a = instantiate("a"), b = instantiate("b");
    fmi2String b738 = "B738";
    fmi2Real heavy = 75000.0;
    double alone, together;
    fmi2Component solo = instantiate("solo");
    fmi2Boolean idle = -1;
    int k;
    CHECK(a && b && solo);
    CHECK(fmi.setString(b, &VR_AIRCRAFT, 1, &b738) == fmi2OK);
    CHECK(fmi.setReal(b, &VR_INITIAL_MASS, 1, &heavy) == fmi2OK);
    CHECK(initialise(a, 0.0) && initialise(b, 0.0) && initialise(solo, 0.0));
    for (k = 0; k < 10; k++) {
        CHECK(fmi.doStep(a, 60.0 * k, 60.0, 0) == fmi2OK);
        CHECK(fmi.doStep(b, 60.0 * k, 60.0, 0) == fmi2OK);
    }
    for (k = 0; k < 10; k++) fmi.doStep(solo, 60.0 * k, 60.0, 0);
    alone = get1(solo, VR_MASS);
    together = get1(a, VR_MASS);
    CHECK(alone == together);
    CHECK(get1(b, VR_MASS) < heavy && get1(b, VR_MASS) != together);
    {
        fmi2String out = NULL;
        CHECK(fmi.getString(b, &VR_AIRCRAFT, 1, &out) == fmi2OK && strcmp(out, "B738") == 0);
        CHECK(fmi.getString(a, &VR_AIRCRAFT, 1, &out) == fmi2OK && strcmp(out, "") == 0);
    }
    CHECK(fmi.getBoolean(a, &VR_FLIGHT_IDLE, 1, &idle) == fmi2OK && idle == 0);
    fmi.freeInstance(a);
    CHECK(fmi.doStep(b, 600.0, 60.0, 0) == fmi2OK); /* b survives a's end */
    fmi.freeInstance(b);
    fmi.freeInstance(solo);
}

/* The value of the AircraftType item named `code` (its `value` attribute). */
static int aircraft_item(const char *code) {
    char key[64];
    const char *p, *v;
    snprintf(key, sizeof key, "<Item name=\"%s\" value=\"", code);
    p = strstr(xml, key);
    v = p ? p + strlen(key) : NULL;
    return v ? atoi(v) : -1;
}

/* The aircraft Enumeration through fmi2SetInteger: the B738 item gives the B738 (as
 * the String does), a value that is no item is refused, and the String wins. */
static void test_aircraft_enumeration(void) {
    fmi2Component by_item = instantiate("item"), by_code = instantiate("code");
    fmi2Integer b738 = aircraft_item("B738"), a320 = aircraft_item("A320"), bad = 0;
    fmi2String code = "B738";
    CHECK(by_item && by_code && b738 > 0 && a320 > 0 && b738 != a320);
    if (!by_item || !by_code) return;
    CHECK(fmi.setInteger(by_item, &VR_AIRCRAFT_ITEM, 1, &bad) == fmi2Error);
    fmi.reset(by_item);
    CHECK(fmi.setInteger(by_item, &VR_AIRCRAFT_ITEM, 1, &b738) == fmi2OK);
    CHECK(fmi.setInteger(by_code, &VR_AIRCRAFT_ITEM, 1, &a320) == fmi2OK);
    CHECK(fmi.setString(by_code, &VR_AIRCRAFT, 1, &code) == fmi2OK);
    CHECK(initialise(by_item, 0.0) && initialise(by_code, 0.0));
    CHECK(fmi.doStep(by_item, 0.0, 60.0, 0) == fmi2OK && fmi.doStep(by_code, 0.0, 60.0, 0) == fmi2OK);
    CHECK(get1(by_item, VR_FUEL_FLOW) == get1(by_code, VR_FUEL_FLOW));
    CHECK(get1(by_item, VR_MASS) == get1(by_code, VR_MASS));
    fmi.freeInstance(by_item);
    fmi.freeInstance(by_code);
}

/* dlclose, then `cycles` times dlopen, instantiate, step, free, dlclose: nothing may
 * depend on having been loaded before, and (under valgrind) nothing may be left. */
static void test_load_unload_cycles(void *lib, const char *path, int cycles) {
    int k, ok = 1;
    dlclose(lib);
    for (k = 0; k < cycles && ok; k++) {
        fmi2Component c;
        lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
        ok = lib != NULL && load(lib);
        if (!ok) break;
        c = instantiate("cycle");
        ok = c != NULL && initialise(c, 0.0) && fmi.doStep(c, 0.0, 60.0, 0) == fmi2OK &&
             get1(c, VR_MASS) < start_of("initial_mass");
        fmi.freeInstance(c);
        dlclose(lib);
    }
    CHECK(ok && k == cycles);
}

int main(int argc, char **argv) {
    char path[4096];
    const char *g, *e;
    void *lib;
    int cycles = argc == 3 ? atoi(argv[2]) : 100;
    if (argc != 2 && argc != 3) {
        fprintf(stderr, "usage: %s UNPACKED_FMU_DIR [CYCLES]\n", argv[0]);
        return 2;
    }
    snprintf(path, sizeof path, "%s/modelDescription.xml", argv[1]);
    xml = read_file(path);
    if (!xml) {
        fprintf(stderr, "cannot read %s\n", path);
        return 2;
    }
    g = strstr(xml, "guid=\"");
    e = g ? strchr(g + 6, '"') : NULL;
    if (!e || (size_t)(e - g - 6) >= sizeof guid) {
        fprintf(stderr, "no guid in %s\n", path);
        return 2;
    }
    memcpy(guid, g + 6, (size_t)(e - g - 6));
    snprintf(path, sizeof path, "%s/binaries/linux64/PollSchumann.so", argv[1]);
    lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "dlopen %s: %s\n", path, dlerror());
        return 2;
    }
    if (!load(lib)) {
        printf("0 passed, 1 failed\n");
        return 1;
    }
    VR_MASS = vr_of("mass");
    VR_FUEL_BURNED = vr_of("fuel_burned");
    VR_FUEL_FLOW = vr_of("fuel_flow");
    VR_THRUST = vr_of("thrust");
    VR_MACH = vr_of("mach");
    VR_TRUE_AIRSPEED = vr_of("true_airspeed");
    VR_RATE_OF_CLIMB = vr_of("rate_of_climb");
    VR_INITIAL_MASS = vr_of("initial_mass");
    VR_AIRCRAFT = vr_of("aircraft_type");
    VR_AIRCRAFT_ITEM = vr_of("aircraft");
    VR_MODEL_STATUS = vr_of("model_status");
    VR_FLIGHT_IDLE = vr_of("flight_idle");

    test_instantiation();
    test_wrong_state_calls();
    test_bad_arguments();
    test_input_derivatives();
    test_stepping_and_mass();
    test_discarded_step();
    test_fmu_state();
    test_independent_instances();
    test_aircraft_enumeration();
    CHECK(log_calls > 0);
    test_load_unload_cycles(lib, path, cycles);
    free(xml);
    printf("%d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}

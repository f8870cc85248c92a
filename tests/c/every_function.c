/* Loads the FMU's library with dlopen, as an importer does, looks up all 44
   fmi2* functions, and
   (a) runs <cycles> instantiate -> setup -> initialize -> <steps> steps ->
       terminate -> free cycles (Co-Simulation);
   (b) calls every function at least once: the FMU-state functions on a
       Co-Simulation instance (save, continue, restore, repeat bit for bit,
       serialize, deserialize into a fresh instance), the remaining
       Co-Simulation and common functions, then a Model Exchange instance
       through event mode, continuous-time mode with a few explicit Euler
       steps, time events, its own FMU state, and the directional derivative
       (fmi2OK or fmi2Error accepted there, nothing else), plus error paths
       that allocate a message (NULL arrays, bad references, bad bytes).
   Built against the official FMI 2.0 headers; meant to run under valgrind.
   Usage: every_function <library.so> <guid> [cycles] [steps]
                         [cs-only <output vr> <input vr> <input value>]
   Without "cs-only" the library is the hexacopter's (its value references
   below). With it, the FMU is one of Co-Simulation only (controller, wind):
   the run uses the given Real output and input, expects Model Exchange to
   be refused at instantiation (NULL, with a message naming fmi2Instantiate),
   and what such an FMU does not provide to be refused with fmi2Error: input
   and output derivatives, the directional derivative, the Model Exchange
   functions on its Co-Simulation instance.
   Prints one line per function of (b) as "<function> <status>" and a summary;
   exits 0 only if every status was the expected one, and every fmi2Error
   that was expected logged a new error message beginning "<function>: ". */
#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fmi2Functions.h"

/* ---------------------------------------------------------------- logger */

static int messages[5];       /* per fmi2Status */
static char last_message[512];

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
  (void)env;
  va_list args;
  va_start(args, message);
  vsnprintf(last_message, sizeof last_message, message, args);
  va_end(args);
  if (status >= fmi2OK && status <= fmi2Fatal) messages[status]++;
  if (status >= fmi2Error && getenv("EVERY_FUNCTION_QUIET") == NULL)
    fprintf(stderr, "[%s|%d|%s] %s\n", name, status, category, last_message);
}

/* ---------------------------------------------------------------- functions */

#define FUNCTIONS(X)                                                                           \
  X(GetTypesPlatform) X(GetVersion) X(SetDebugLogging) X(Instantiate)         \
  X(FreeInstance) X(SetupExperiment) X(EnterInitializationMode)                   \
  X(ExitInitializationMode) X(Terminate) X(Reset) X(GetReal) X(GetInteger) \
  X(GetBoolean) X(GetString) X(SetReal) X(SetInteger) X(SetBoolean)        \
  X(SetString) X(GetFMUstate) X(SetFMUstate) X(FreeFMUstate)                   \
  X(SerializedFMUstateSize) X(SerializeFMUstate) X(DeSerializeFMUstate)            \
  X(GetDirectionalDerivative) X(EnterEventMode) X(NewDiscreteStates)               \
  X(EnterContinuousTimeMode) X(CompletedIntegratorStep) X(SetTime)                 \
  X(SetContinuousStates) X(GetDerivatives) X(GetEventIndicators)                   \
  X(GetContinuousStates) X(GetNominalsOfContinuousStates)                              \
  X(SetRealInputDerivatives) X(GetRealOutputDerivatives) X(DoStep)                 \
  X(CancelStep) X(GetStatus) X(GetRealStatus) X(GetIntegerStatus)              \
  X(GetBooleanStatus) X(GetStringStatus)

/* The functions, looked up by name: F.GetReal is fmi2GetReal. */
#define DECLARE(name) fmi2##name##TYPE *name;
static struct { FUNCTIONS(DECLARE) } F;

static int load(void *lib) {
  int count = 0;
#define LOAD(name)                                                          \
  F.name = (fmi2##name##TYPE *)dlsym(lib, "fmi2" #name);                     \
  if (!F.name) { fprintf(stderr, "missing fmi2%s\n", #name); return -1; } \
  count++;
  FUNCTIONS(LOAD)
  return count;
}

/* ---------------------------------------------------------------- checks */

static int failures = 0;
static int checked = 0;

/* Prints "<what> <status>" and counts a failure unless status is in `allowed`
   (a bit mask of fmi2Status values). An allowed fmi2Error must have logged a
   new error message that begins with "<what>: " (errors_before: the count of
   error messages before the call; -1: not checked). */
static void expect_logged(const char *what, fmi2Status status, unsigned allowed, int errors_before) {
  checked++;
  printf("%s %d\n", what, (int)status);
  if (status < fmi2OK || status > fmi2Pending || !((1u << status) & allowed)) {
    failures++;
    fprintf(stderr, "UNEXPECTED: %s returned %d (last message: %s)\n", what, (int)status, last_message);
  } else if (status == fmi2Error && errors_before >= 0) {
    size_t n = strlen(what);
    if (messages[fmi2Error] == errors_before || strncmp(last_message, what, n) != 0 || last_message[n] != ':') {
      failures++;
      fprintf(stderr, "UNEXPECTED: %s returned fmi2Error without its message (last message: %s)\n", what,
              last_message);
    }
  }
}

static void expect(const char *what, fmi2Status status, unsigned allowed) {
  expect_logged(what, status, allowed, -1);
}

#define OK (1u << fmi2OK)
#define WARN (1u << fmi2Warning)
#define DISCARD (1u << fmi2Discard)
#define ERR (1u << fmi2Error)
#define CALL(name, args, allowed)                                       \
  do {                                                                  \
    int errors_before_ = messages[fmi2Error];                           \
    fmi2Status status_ = F.name args;                                   \
    expect_logged("fmi2" #name, status_, (allowed), errors_before_);    \
  } while (0)
#define TRUE_OR_FAIL(what, cond) expect(what, (cond) ? fmi2OK : fmi2Error, OK)

/* Value references (docs/interface.md; checked against modelDescription.xml by the pytest). */
static const fmi2ValueReference VR_Z = 3, VR_VZ = 6, VR_DER_VZ = 42, VR_Z0 = 212, VR_MASS = 200;
static const fmi2ValueReference VR_CMD[6] = {100, 101, 102, 103, 104, 105};
static const fmi2ValueReference VR_Z_REF = 111, VR_CONTROL_MODE = 0, VR_GROUND = 0;
#define NX 19
#define NZ 1

/* What the run is about: the hexacopter (full) or a Co-Simulation-only FMU
   with one Real output and one Real input. */
static struct {
  int full;
  fmi2ValueReference out, in;
  double in_value;
} P;

static fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};

static fmi2Component cs_instance(const char *guid, const char *name) {
  fmi2Component c = F.Instantiate(name, fmi2CoSimulation, guid, "", &callbacks, fmi2False, fmi2False);
  if (!c) { fprintf(stderr, "fmi2Instantiate(%s) failed\n", name); exit(4); }
  return c;
}

static double get_real(fmi2Component c, fmi2ValueReference vr) {
  double x = NAN;
  if (F.GetReal(c, &vr, 1, &x) != fmi2OK) failures++;
  return x;
}

/* ---------------------------------------------------------------- (a) */

static int cycles_run(const char *guid, int cycles, int steps) {
  double w[6] = {300, 300, 300, 300, 300, 300};
  for (int cycle = 0; cycle < cycles; cycle++) {
    fmi2Component c = cs_instance(guid, "cycle");
    if (F.SetupExperiment(c, fmi2False, 0, 0, fmi2True, 1.0) != fmi2OK) return 3;
    if (F.EnterInitializationMode(c) != fmi2OK) return 3;
    if (F.ExitInitializationMode(c) > fmi2Warning) return 3;
    if ((P.full ? F.SetReal(c, VR_CMD, 6, w) : F.SetReal(c, &P.in, 1, &P.in_value)) != fmi2OK) return 3;
    for (int k = 0; k < steps; k++)
      if (F.DoStep(c, k * 1e-3, 1e-3, fmi2True) != fmi2OK) return 3;
    if (F.Terminate(c) != fmi2OK) return 3;
    F.FreeInstance(c);
  }
  return 0;
}

/* ---------------------------------------------------------------- (b) Co-Simulation */

static void step(fmi2Component c, double *t, int n) {
  for (int k = 0; k < n; k++, *t += 0.01)
    if (F.DoStep(c, *t, 0.01, fmi2False) != fmi2OK) failures++;
}

static void co_simulation(const char *guid) {
  fmi2Component c = cs_instance(guid, "cs");
  CALL(SetDebugLogging, (c, fmi2False, 0, NULL), OK);
  const fmi2String categories[] = {"logStatusError", "logStatusWarning"};
  CALL(SetDebugLogging, (c, fmi2True, 2, categories), OK);
  CALL(SetupExperiment, (c, fmi2True, 1e-6, 0.0, fmi2True, 10.0), OK);
  double z0 = 1.0;
  if (P.full) CALL(SetReal, (c, &VR_Z0, 1, &z0), OK);
  CALL(EnterInitializationMode, (c), OK);
  fmi2Integer mode = 0;
  fmi2Boolean ground = fmi2True;
  if (P.full) {
    CALL(SetInteger, (c, &VR_CONTROL_MODE, 1, &mode), OK);
    CALL(SetBoolean, (c, &VR_GROUND, 1, &ground), OK);
  } else {
    /* No references: nothing to do. */
    CALL(SetInteger, (c, NULL, 0, NULL), OK);
    CALL(SetBoolean, (c, NULL, 0, NULL), OK);
  }
  CALL(ExitInitializationMode, (c), OK | WARN);
  fmi2Integer order[6] = {1, 1, 1, 1, 1, 1};
  double slope[6] = {5, 5, 5, 5, 5, 5};
  if (P.full) {
    double w[6] = {290, 291, 292, 293, 294, 295};
    CALL(SetReal, (c, VR_CMD, 6, w), OK);
    CALL(SetRealInputDerivatives, (c, VR_CMD, 6, order, slope), OK);
  } else {
    CALL(SetReal, (c, &P.in, 1, &P.in_value), OK);
    /* canInterpolateInputs="false": input derivatives are not provided. */
    CALL(SetRealInputDerivatives, (c, &P.in, 1, order, slope), ERR);
  }
  double t = 0;
  step(c, &t, 10);

  /* Save, continue, restore, continue again: bit for bit the same. */
  fmi2FMUstate s = NULL;
  CALL(GetFMUstate, (c, &s), OK);
  TRUE_OR_FAIL("fmi2GetFMUstate wrote a state", s != NULL);
  double t_saved = t, z_saved = get_real(c, P.out);
  step(c, &t, 20);
  double z_a = get_real(c, P.out);
  CALL(SetFMUstate, (c, s), OK);
  TRUE_OR_FAIL(P.full ? "restored z" : "restored output", get_real(c, P.out) == z_saved);
  t = t_saved;
  step(c, &t, 20);
  /* The hexacopter moves; a Co-Simulation-only FMU's output may hold still. */
  TRUE_OR_FAIL("repeated continuation is bit-identical", get_real(c, P.out) == z_a && (!P.full || z_a != z_saved));
  /* In place: the same pointer comes back. */
  fmi2FMUstate same = s;
  CALL(GetFMUstate, (c, &same), OK);
  TRUE_OR_FAIL("fmi2GetFMUstate reused *FMUstate", same == s);

  size_t size = 0;
  CALL(SerializedFMUstateSize, (c, s, &size), OK);
  TRUE_OR_FAIL("serialized size is plausible", size > 24 && size < 65536);
  fmi2Byte *bytes = malloc(size);
  CALL(SerializeFMUstate, (c, s, bytes, size), OK);
  CALL(SerializeFMUstate, (c, s, bytes, size / 2), ERR);

  /* Deserialized into a fresh instance that was only instantiated. */
  fmi2Component fresh = cs_instance(guid, "fresh");
  fmi2FMUstate s2 = NULL;
  CALL(DeSerializeFMUstate, (fresh, bytes, size, &s2), OK);
  CALL(SetFMUstate, (fresh, s2), OK);
  double t2 = t;
  step(fresh, &t2, 5);
  step(c, &t, 5);
  TRUE_OR_FAIL("deserialized continuation is bit-identical", get_real(fresh, P.out) == get_real(c, P.out));
  /* Bad bytes: refused with a message, *FMUstate untouched. */
  fmi2FMUstate untouched = NULL;
  bytes[size / 2] ^= 0x10;
  CALL(DeSerializeFMUstate, (fresh, bytes, size, &untouched), ERR);
  CALL(DeSerializeFMUstate, (fresh, bytes, 7, &untouched), ERR);
  TRUE_OR_FAIL("a failed deserialization leaves *FMUstate", untouched == NULL);
  free(bytes);
  CALL(SetFMUstate, (fresh, NULL), ERR);
  CALL(FreeFMUstate, (fresh, &s2), OK);
  TRUE_OR_FAIL("fmi2FreeFMUstate wrote NULL", s2 == NULL);
  CALL(FreeFMUstate, (fresh, &s2), OK); /* NULL: nothing to do */
  CALL(Terminate, (fresh), OK);
  F.FreeInstance(fresh);

  /* The remaining Co-Simulation and common functions. */
  fmi2ValueReference refs[3] = {VR_Z, VR_VZ, VR_Z};
  double out[3];
  fmi2Integer ints[1];
  fmi2Boolean bools[1];
  if (P.full) {
    CALL(GetRealOutputDerivatives, (c, refs, 3, order, out), OK);
    TRUE_OR_FAIL("dz/dt is vz", out[0] == get_real(c, VR_VZ));
    CALL(GetInteger, (c, &VR_CONTROL_MODE, 1, ints), OK);
    CALL(GetBoolean, (c, &VR_GROUND, 1, bools), OK);
  } else {
    /* maxOutputDerivativeOrder="0": output derivatives are not provided. */
    CALL(GetRealOutputDerivatives, (c, &P.out, 1, order, out), ERR);
    CALL(GetInteger, (c, NULL, 0, ints), OK);
    CALL(GetBoolean, (c, NULL, 0, bools), OK);
  }
  fmi2String strings[1];
  CALL(GetString, (c, NULL, 0, strings), OK);
  CALL(SetString, (c, NULL, 0, NULL), OK);
  fmi2Status status_value;
  double real_value;
  fmi2Integer int_value;
  fmi2Boolean bool_value;
  fmi2String string_value;
  CALL(GetStatus, (c, fmi2DoStepStatus, &status_value), DISCARD);
  CALL(GetRealStatus, (c, fmi2LastSuccessfulTime, &real_value), OK);
  TRUE_OR_FAIL("fmi2LastSuccessfulTime", real_value == t);
  CALL(GetIntegerStatus, (c, fmi2DoStepStatus, &int_value), DISCARD);
  CALL(GetBooleanStatus, (c, fmi2Terminated, &bool_value), OK);
  CALL(GetStringStatus, (c, fmi2PendingStatus, &string_value), DISCARD);
  CALL(CancelStep, (c), ERR);
  fmi2ValueReference unknown[1] = {VR_DER_VZ}, known[1] = {VR_CMD[0]};
  double seed[1] = {1.0}, sensitivity[1];
  if (P.full) CALL(GetDirectionalDerivative, (c, unknown, 1, known, 1, seed, sensitivity), OK | ERR);
  else CALL(GetDirectionalDerivative, (c, &P.out, 1, &P.in, 1, seed, sensitivity), ERR); /* not provided */

  /* Error paths that format and log a message. */
  fmi2ValueReference bad = 99999;
  double nan = NAN;
  CALL(GetReal, (c, &bad, 1, out), ERR);
  CALL(SetReal, (c, &P.in, 1, &nan), ERR);
  if (P.full) CALL(SetReal, (c, &VR_MASS, 1, &z0), ERR); /* fixed parameter after initialization */
  CALL(GetReal, (c, NULL, 3, out), ERR);
  CALL(DoStep, (c, t + 1.0, 0.01, fmi2True), ERR);
  CALL(DoStep, (c, t, -0.01, fmi2True), ERR);
  CALL(EnterEventMode, (c), ERR); /* Model Exchange only */
  const fmi2String unknown_category[] = {"logNonsense"};
  CALL(SetDebugLogging, (c, fmi2True, 1, unknown_category), ERR);
  TRUE_OR_FAIL("fmi2Instantiate refuses a wrong GUID",
               F.Instantiate("x", fmi2CoSimulation, "{wrong}", "", &callbacks, fmi2False, fmi2False) == NULL);
  if (!P.full) {
    /* The Model Exchange functions, on a Co-Simulation instance (the
       hexacopter's run calls them on its Model Exchange instance). */
    fmi2EventInfo info;
    fmi2Boolean enter, terminate;
    double x[NX] = {0};
    CALL(NewDiscreteStates, (c, &info), ERR);
    CALL(EnterContinuousTimeMode, (c), ERR);
    CALL(CompletedIntegratorStep, (c, fmi2True, &enter, &terminate), ERR);
    CALL(SetTime, (c, t), ERR);
    CALL(SetContinuousStates, (c, x, NX), ERR);
    CALL(GetDerivatives, (c, x, NX), ERR);
    CALL(GetEventIndicators, (c, x, NZ), ERR);
    CALL(GetContinuousStates, (c, x, NX), ERR);
    CALL(GetNominalsOfContinuousStates, (c, x, NX), ERR);
  }

  CALL(FreeFMUstate, (c, &s), OK);
  CALL(Terminate, (c), OK);
  CALL(Reset, (c), OK);
  F.FreeInstance(c);
}

/* ---------------------------------------------------------------- (b) Model Exchange */

static void event_iteration(fmi2Component c, fmi2EventInfo *info) {
  int guard = 0;
  do {
    CALL(NewDiscreteStates, (c, info), OK);
  } while (info->newDiscreteStatesNeeded && ++guard < 100);
}

static void model_exchange(const char *guid) {
  if (!P.full) {
    /* A Co-Simulation-only FMU refuses Model Exchange: NULL, and an error
       message naming fmi2Instantiate. */
    int before = messages[fmi2Error];
    fmi2Component c = F.Instantiate("me", fmi2ModelExchange, guid, "", &callbacks, fmi2False, fmi2False);
    const char *what = "fmi2Instantiate";
    size_t n = strlen(what);
    int ok = c == NULL && messages[fmi2Error] > before && strncmp(last_message, what, n) == 0 &&
             last_message[n] == ':';
    checked++;
    printf("%s (fmi2ModelExchange) refused %d\n", what, ok ? 0 : 1);
    if (!ok) {
      failures++;
      fprintf(stderr, "UNEXPECTED: %s (fmi2ModelExchange) was not refused with a message (last message: %s)\n",
              what, last_message);
    }
    if (c) F.FreeInstance(c);
    return;
  }
  fmi2Component c = F.Instantiate("me", fmi2ModelExchange, guid, "", &callbacks, fmi2False, fmi2True);
  if (!c) { fprintf(stderr, "fmi2Instantiate(me) failed\n"); exit(4); }
  double x_nominal[NX];
  CALL(GetNominalsOfContinuousStates, (c, x_nominal, NX), OK | ERR); /* allowed in Instantiated by FMI 2.0 */
  CALL(SetupExperiment, (c, fmi2False, 0, 0.0, fmi2True, 1.0), OK);
  CALL(EnterInitializationMode, (c), OK);
  fmi2Integer mode = 1; /* attitude control: controller samples are time events */
  CALL(SetInteger, (c, &VR_CONTROL_MODE, 1, &mode), OK);
  double z_ref = 2.0;
  CALL(SetReal, (c, &VR_Z_REF, 1, &z_ref), OK);
  CALL(ExitInitializationMode, (c), OK | WARN);

  fmi2EventInfo info;
  event_iteration(c, &info);
  TRUE_OR_FAIL("a time event is announced", info.nextEventTimeDefined && info.nextEventTime > 0);
  CALL(EnterContinuousTimeMode, (c), OK);
  double x[NX], dx[NX], z[NZ];
  CALL(GetContinuousStates, (c, x, NX), OK);
  CALL(GetNominalsOfContinuousStates, (c, x_nominal, NX), OK);
  CALL(GetDerivatives, (c, dx, NX), OK);
  CALL(GetEventIndicators, (c, z, NZ), OK);

  /* Explicit Euler through a few controller samples (time events). */
  double t = 0, h = 2.5e-4;
  int events = 0;
  for (int k = 0; k < 40; k++) {
    double t_next = t + h;
    int time_event = info.nextEventTimeDefined && t_next >= info.nextEventTime;
    if (time_event) t_next = info.nextEventTime;
    for (int i = 0; i < NX; i++) x[i] += (t_next - t) * dx[i];
    t = t_next;
    expect("fmi2SetTime", F.SetTime(c, t), OK);
    expect("fmi2SetContinuousStates", F.SetContinuousStates(c, x, NX), OK);
    expect("fmi2GetDerivatives", F.GetDerivatives(c, dx, NX), OK);
    expect("fmi2GetEventIndicators", F.GetEventIndicators(c, z, NZ), OK);
    fmi2Boolean enter = fmi2True, terminate = fmi2True;
    expect("fmi2CompletedIntegratorStep", F.CompletedIntegratorStep(c, fmi2True, &enter, &terminate), OK);
    if (time_event || enter) {
      events++;
      expect("fmi2EnterEventMode", F.EnterEventMode(c), OK);
      event_iteration(c, &info);
      if (info.valuesOfContinuousStatesChanged) expect("fmi2GetContinuousStates", F.GetContinuousStates(c, x, NX), OK);
      expect("fmi2EnterContinuousTimeMode", F.EnterContinuousTimeMode(c), OK);
      expect("fmi2GetDerivatives", F.GetDerivatives(c, dx, NX), OK);
    }
  }
  TRUE_OR_FAIL("time events happened", events >= 5);

  /* FMU state of a Model Exchange instance. */
  fmi2FMUstate s = NULL;
  CALL(GetFMUstate, (c, &s), OK);
  double x_saved[NX], x_now[NX];
  CALL(GetContinuousStates, (c, x_saved, NX), OK);
  for (int i = 0; i < NX; i++) x[i] += 0.1;
  CALL(SetContinuousStates, (c, x, NX), OK);
  CALL(SetFMUstate, (c, s), OK);
  CALL(GetContinuousStates, (c, x_now, NX), OK);
  TRUE_OR_FAIL("ME states restored", memcmp(x_now, x_saved, sizeof x_now) == 0);
  size_t size = 0;
  CALL(SerializedFMUstateSize, (c, s, &size), OK);
  fmi2Byte *bytes = malloc(size);
  CALL(SerializeFMUstate, (c, s, bytes, size), OK);
  CALL(DeSerializeFMUstate, (c, bytes, size, &s), OK);
  free(bytes);
  /* An ME state does not go into a CS instance. */
  fmi2Component cs = cs_instance(guid, "cs-for-me-state");
  CALL(SetFMUstate, (cs, s), ERR);
  F.FreeInstance(cs);
  CALL(FreeFMUstate, (c, &s), OK);

  /* Directional derivative: d der(vz) / d vz. */
  fmi2ValueReference unknown[1] = {VR_DER_VZ}, known[1] = {VR_VZ};
  double seed[1] = {1.0}, sensitivity[1];
  CALL(GetDirectionalDerivative, (c, unknown, 1, known, 1, seed, sensitivity), OK | ERR);

  /* Error paths of the ME functions. */
  double nan = NAN;
  CALL(GetDerivatives, (c, dx, NX - 1), ERR);
  CALL(GetEventIndicators, (c, z, 2), ERR);
  CALL(SetTime, (c, nan), ERR);
  x[3] = nan;
  CALL(SetContinuousStates, (c, x, NX), ERR);
  CALL(NewDiscreteStates, (c, &info), ERR); /* not in continuous-time mode */
  CALL(DoStep, (c, t, 0.01, fmi2True), ERR); /* Co-Simulation only */

  CALL(Terminate, (c), OK);
  CALL(GetContinuousStates, (c, x, NX), OK);
  F.FreeInstance(c);
}

int main(int argc, char **argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: every_function <library.so> <guid> [cycles] [steps] "
                    "[cs-only <output vr> <input vr> <input value>]\n");
    return 1;
  }
  int cycles = argc > 3 ? atoi(argv[3]) : 10000;
  int steps = argc > 4 ? atoi(argv[4]) : 3;
  P.full = 1;
  P.out = VR_Z;
  P.in = VR_CMD[0];
  P.in_value = 300;
  if (argc > 5) {
    if (argc != 9 || strcmp(argv[5], "cs-only") != 0) { fprintf(stderr, "bad arguments\n"); return 1; }
    P.full = 0;
    P.out = (fmi2ValueReference)strtoul(argv[6], NULL, 10);
    P.in = (fmi2ValueReference)strtoul(argv[7], NULL, 10);
    P.in_value = strtod(argv[8], NULL);
  }
  void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
  if (!lib) { fprintf(stderr, "%s\n", dlerror()); return 2; }
  int found = load(lib);
  if (found != 44) return 2;
  printf("functions: %d\n", found);
  printf("fmi2GetVersion %s\nfmi2GetTypesPlatform %s\n", F.GetVersion(), F.GetTypesPlatform());
  if (strcmp(F.GetVersion(), "2.0") != 0 || strcmp(F.GetTypesPlatform(), "default") != 0) failures++;

  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  int rc = cycles_run(argv[2], cycles, steps);
  clock_gettime(CLOCK_MONOTONIC, &t1);
  if (rc) { fprintf(stderr, "a cycle failed (last message: %s)\n", last_message); return rc; }
  printf("cycles: %d x %d steps in %.3f s\n", cycles, steps,
         (t1.tv_sec - t0.tv_sec) + 1e-9 * (t1.tv_nsec - t0.tv_nsec));

  co_simulation(argv[2]);
  model_exchange(argv[2]);
  printf("checked: %d, failures: %d, messages: ok %d, warning %d, discard %d, error %d, fatal %d\n", checked,
         failures, messages[0], messages[1], messages[2], messages[3], messages[4]);
  dlclose(lib);
  return failures || messages[fmi2Fatal] ? 5 : 0;
}

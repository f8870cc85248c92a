/* The FMI 3.0 twin of every_function.c. Loads the FMU's library with dlopen,
   as an importer does, looks up all 75 fmi3* functions of fmi3FunctionTypes.h
   (a missing one fails), and
   (a) runs <cycles> instantiate -> initialize -> <steps> steps -> terminate
       -> free cycles: Co-Simulation, and for an FMU that offers it every
       second cycle Model Exchange (event iteration, <steps> explicit Euler
       steps up to the first time event, the event);
   (b) calls every function at least once in a legal sequence:
       Co-Simulation (start values, initialization with the internal
       controller, a DoStep loop, the FMU-state functions: save, continue,
       restore, repeat bit for bit, serialize, deserialize into a fresh
       instance; output derivatives; directional and adjoint derivatives,
       the adjoint checked against the transposed directional derivatives;
       Terminate, Reset and a second run), Model Exchange (event mode,
       continuous-time mode, explicit Euler steps with the time events of
       nextEventTime, its own FMU state, the derivatives against states and
       inputs), the functions this FMU refuses (the other variable types,
       strings, binaries, clocks, configuration mode, scheduled execution,
       variable dependencies, ...), each expected to return fmi3Error with a
       logged message that names it, error paths, and every function with a
       NULL instance (fmi3Error, nothing logged, no crash).
   Built against the official FMI 3.0 headers; meant to run under valgrind.
   Usage: every_function3 <library.so> <instantiationToken> [cycles] [steps]
                          [cs-only <output vr> <input vr> <input value>]
   Without "cs-only" the library is the hexacopter's (its value references
   below). With it, the FMU is one of Co-Simulation only (controller, wind):
   the run uses the given Float64 output and input, expects Model Exchange
   to be refused at instantiation, and the derivative functions (not
   provided) to be refused.
   Prints one line per call of (b) as "<function> <status>" and a summary;
   exits 0 only if every status was the expected one. */
#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include <dlfcn.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fmi3Functions.h"

/* ---------------------------------------------------------------- logger */

static int messages[5]; /* per fmi3Status */
static char last_message[512];
static int quiet;

/* The instance environment is the instance's name: the logger prints it. */
static void logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
  snprintf(last_message, sizeof last_message, "%s", message ? message : "(null)");
  if (status >= fmi3OK && status <= fmi3Fatal) messages[status]++;
  if (status >= fmi3Error && !quiet)
    fprintf(stderr, "[%s|%d|%s] %s\n", env ? (const char *)env : "(no environment)", status,
            category ? category : "(null)", last_message);
}

static int all_messages(void) { return messages[0] + messages[1] + messages[2] + messages[3] + messages[4]; }

/* ---------------------------------------------------------------- functions */

/* In the order of fmi3FunctionTypes.h. */
#define FUNCTIONS(X)                                                                                      \
  X(GetVersion) X(SetDebugLogging) X(InstantiateModelExchange) X(InstantiateCoSimulation)                 \
  X(InstantiateScheduledExecution) X(FreeInstance) X(EnterInitializationMode) X(ExitInitializationMode)  \
  X(EnterEventMode) X(Terminate) X(Reset) X(GetFloat32) X(GetFloat64) X(GetInt8) X(GetUInt8) X(GetInt16) \
  X(GetUInt16) X(GetInt32) X(GetUInt32) X(GetInt64) X(GetUInt64) X(GetBoolean) X(GetString)              \
  X(GetBinary) X(GetClock) X(SetFloat32) X(SetFloat64) X(SetInt8) X(SetUInt8) X(SetInt16) X(SetUInt16)  \
  X(SetInt32) X(SetUInt32) X(SetInt64) X(SetUInt64) X(SetBoolean) X(SetString) X(SetBinary) X(SetClock) \
  X(GetNumberOfVariableDependencies) X(GetVariableDependencies) X(GetFMUState) X(SetFMUState)            \
  X(FreeFMUState) X(SerializedFMUStateSize) X(SerializeFMUState) X(DeserializeFMUState)                  \
  X(GetDirectionalDerivative) X(GetAdjointDerivative) X(EnterConfigurationMode)                          \
  X(ExitConfigurationMode) X(GetIntervalDecimal) X(GetIntervalFraction) X(GetShiftDecimal)               \
  X(GetShiftFraction) X(SetIntervalDecimal) X(SetIntervalFraction) X(SetShiftDecimal)                    \
  X(SetShiftFraction) X(EvaluateDiscreteStates) X(UpdateDiscreteStates) X(EnterContinuousTimeMode)       \
  X(CompletedIntegratorStep) X(SetTime) X(SetContinuousStates) X(GetContinuousStateDerivatives)          \
  X(GetEventIndicators) X(GetContinuousStates) X(GetNominalsOfContinuousStates)                          \
  X(GetNumberOfEventIndicators) X(GetNumberOfContinuousStates) X(EnterStepMode) X(GetOutputDerivatives)  \
  X(DoStep) X(ActivateModelPartition)

/* The functions, looked up by name: F.GetFloat64 is fmi3GetFloat64. */
#define DECLARE(name) fmi3##name##TYPE *name;
static struct { FUNCTIONS(DECLARE) } F;

static int load(void *lib) {
  int count = 0, missing = 0;
#define LOAD(name)                                                             \
  F.name = (fmi3##name##TYPE *)dlsym(lib, "fmi3" #name);                       \
  if (F.name) count++;                                                         \
  else { fprintf(stderr, "missing fmi3%s\n", #name); missing++; }
  FUNCTIONS(LOAD)
  return missing ? -1 : count;
}

/* ---------------------------------------------------------------- checks */

static int failures = 0;
static int checked = 0;

/* Prints "<what> <status>" and counts a failure unless status is in `allowed`
   (a bit mask of fmi3Status values). An fmi3Error must have logged a new
   error message that begins with "<what>: " (errors_before: the count of
   error messages before the call; -1 for a call that has no instance to
   log through, which must log nothing). */
static void expect(const char *what, fmi3Status status, unsigned allowed, int errors_before, int all_before) {
  checked++;
  printf("%s %d\n", what, (int)status);
  if (status < fmi3OK || status > fmi3Fatal || !((1u << status) & allowed)) {
    failures++;
    fprintf(stderr, "UNEXPECTED: %s returned %d (last message: %s)\n", what, (int)status, last_message);
  } else if (errors_before < 0) {
    if (all_messages() != all_before) {
      failures++;
      fprintf(stderr, "UNEXPECTED: %s without an instance logged: %s\n", what, last_message);
    }
  } else if (status == fmi3Error) {
    size_t n = strlen(what);
    if (messages[fmi3Error] == errors_before || strncmp(last_message, what, n) != 0 || last_message[n] != ':') {
      failures++;
      fprintf(stderr, "UNEXPECTED: %s returned fmi3Error without its message (last message: %s)\n", what,
              last_message);
    }
  }
}

#define OK (1u << fmi3OK)
#define WARN (1u << fmi3Warning)
#define ERR (1u << fmi3Error)
/* FMI 3.0 (2.3): an instance that returns fmi3Error is in Terminated. A call
   that may be refused saves the state of the instance under test (`guarded`)
   first and restores it after a refusal, so that the sequence goes on where
   it was; the refusal itself is checked by `expect` before that. */
static fmi3Instance guarded;
static fmi3FMUState guard_state;
static void guard(fmi3Instance c) { guarded = c; }
static void unguard(void) {
  if (guard_state) F.FreeFMUState(guarded, &guard_state);
  guarded = NULL;
}
#define CALL(name, args, allowed)                                                 \
  do {                                                                            \
    int errors_before_ = messages[fmi3Error], all_before_ = all_messages();       \
    int protect_ = ((allowed) & ERR) && guarded && F.GetFMUState(guarded, &guard_state) == fmi3OK; \
    fmi3Status status_ = F.name args;                                             \
    expect("fmi3" #name, status_, (allowed), errors_before_, all_before_);        \
    if (protect_ && status_ == fmi3Error) F.SetFMUState(guarded, guard_state);    \
  } while (0)
/* A call on a NULL instance: fmi3Error, and nothing logged. */
#define NULL_CALL(name, args)                                                     \
  do {                                                                            \
    int all_before_ = all_messages();                                             \
    fmi3Status status_ = F.name args;                                             \
    expect("fmi3" #name, status_, ERR, -1, all_before_);                          \
  } while (0)
#define TRUE_OR_FAIL(what, cond) expect(what, (cond) ? fmi3OK : fmi3Error, OK, 0, 0)

/* ---------------------------------------------------------------- the FMU */

/* The hexacopter's value references (docs/interface.md; checked against
   modelDescription.xml by tests/python/test_valgrind.py). Integer and
   Boolean references are numbered apart from the Float64 ones, as in the
   FMI 2.0 model description. */
static const fmi3ValueReference VR_Z = 3, VR_VZ = 6, VR_DER_VZ = 42, VR_Z0 = 212, VR_MASS = 200;
static const fmi3ValueReference VR_CMD[6] = {100, 101, 102, 103, 104, 105};
/* FMI 3.0 numbers Int32 variables from 1000 and Boolean ones from 2000 (unique across types). */
static const fmi3ValueReference VR_Z_REF = 111, VR_CONTROL_MODE = 1000, VR_GROUND = 2000;
/* Unknowns and knowns of the derivative checks. */
static const fmi3ValueReference VR_DER_VX = 40, VR_DER_VY = 41, VR_DER_P = 47, VR_DER_MOTOR1 = 76;
static const fmi3ValueReference VR_MOTOR_SPEED1 = 17, VR_AIRSPEED = 66;
static const fmi3ValueReference VR_VX = 4, VR_Q1 = 8, VR_P = 14, VR_MOTOR_STATE1 = 70;
static const fmi3ValueReference VR_WIND_X = 112, VR_WIND_Y = 113, VR_FORCE_EXT_Z = 117, VR_TORQUE_EXT_X = 118;
static const fmi3ValueReference VR_HEALTH1 = 121;
/* The effects beyond the paper, on for the derivative checks (as in
   test_directional_derivatives.py): motor lag (time constants up, down),
   body drag (x, y, z) and rotor drag. */
static const fmi3ValueReference VR_EXTRAS[6] = {222, 223, 224, 225, 226, 227};
static const double EXTRAS[6] = {0.0125, 0.025, 0.3, 0.4, 0.6, 8e-4};
#define NX 19
#define NZ 1

/* What the run is about: the hexacopter (full) or a Co-Simulation-only FMU
   with one Float64 output and one Float64 input. */
static struct {
  int full;
  fmi3ValueReference out, in;
  double in_value;
} P;

static const char *token;

static fmi3Instance cs_instance(const char *name) {
  fmi3Instance c = F.InstantiateCoSimulation(name, token, NULL, fmi3False, fmi3False, fmi3False, fmi3False, NULL,
                                             0, (fmi3InstanceEnvironment)name, logger, NULL);
  if (!c) { fprintf(stderr, "fmi3InstantiateCoSimulation(%s) failed (%s)\n", name, last_message); exit(4); }
  return c;
}

static fmi3Instance me_instance(const char *name, fmi3Boolean logging_on) {
  fmi3Instance c =
      F.InstantiateModelExchange(name, token, NULL, fmi3False, logging_on, (fmi3InstanceEnvironment)name, logger);
  if (!c) { fprintf(stderr, "fmi3InstantiateModelExchange(%s) failed (%s)\n", name, last_message); exit(4); }
  return c;
}

/* An instantiation that must fail: NULL, and an error message naming `what`. */
static void refused_instantiation(const char *what, fmi3Instance c, int errors_before) {
  checked++;
  size_t n = strlen(what);
  int ok = c == NULL && messages[fmi3Error] > errors_before && strncmp(last_message, what, n) == 0 &&
           last_message[n] == ':';
  printf("%s refused %d\n", what, ok ? 0 : 1);
  if (!ok) {
    failures++;
    fprintf(stderr, "UNEXPECTED: %s was not refused with a message (last message: %s)\n", what, last_message);
  }
  if (c) F.FreeInstance(c);
}

static double get_float64(fmi3Instance c, fmi3ValueReference vr) {
  double x = NAN;
  if (F.GetFloat64(c, &vr, 1, &x, 1) != fmi3OK) failures++;
  return x;
}

/* Steps of 10 ms from *t; every step must end where it was asked to, with
   no event, no early return and no request to terminate. */
static void step(fmi3Instance c, double *t, int n) {
  for (int k = 0; k < n; k++) {
    fmi3Boolean event = fmi3True, terminate = fmi3True, early = fmi3True;
    double last = NAN;
    if (F.DoStep(c, *t, 0.01, fmi3False, &event, &terminate, &early, &last) != fmi3OK || event || terminate ||
        early || fabs(last - (*t + 0.01)) > 1e-12) {
      failures++;
      fprintf(stderr, "UNEXPECTED: fmi3DoStep at %g (last message: %s)\n", *t, last_message);
    }
    *t += 0.01;
  }
}

/* One event iteration in Event Mode, until no further update is needed. */
static void event_iteration(fmi3Instance c, fmi3Boolean *values_changed, fmi3Boolean *time_defined,
                            double *next_time) {
  fmi3Boolean again = fmi3False, terminate = fmi3False, nominals = fmi3False;
  int guard = 0;
  *values_changed = fmi3False;
  do {
    fmi3Boolean changed = fmi3False;
    CALL(UpdateDiscreteStates, (c, &again, &terminate, &nominals, &changed, time_defined, next_time), OK);
    if (changed) *values_changed = fmi3True;
    if (terminate) { failures++; fprintf(stderr, "UNEXPECTED: terminateSimulation at an event\n"); }
  } while (again && ++guard < 100);
}

/* ---------------------------------------------------------------- (a) */

/* A step of a cycle that must succeed. */
#define CYCLE(cond)                                                                          \
  if (!(cond)) {                                                                             \
    fprintf(stderr, "cycle %d: %s failed (last message: %s)\n", cycle, #cond, last_message); \
    return 3;                                                                                \
  }

static int cycles_run(int cycles, int steps) {
  double w[6] = {300, 300, 300, 300, 300, 300};
  for (int cycle = 0; cycle < cycles; cycle++) {
    if (P.full && cycle % 2 == 1) {
      /* Model Exchange: to the first time event in `steps` Euler steps. */
      fmi3Instance c = F.InstantiateModelExchange("cycle", token, NULL, fmi3False, fmi3False,
                                                  (fmi3InstanceEnvironment) "cycle", logger);
      CYCLE(c != NULL);
      CYCLE(F.EnterInitializationMode(c, fmi3False, 0, 0, fmi3True, 1.0) == fmi3OK);
      const fmi3Int32 mode = 1; /* the internal controller: its samples are time events */
      CYCLE(F.SetInt32(c, &VR_CONTROL_MODE, 1, &mode, 1) == fmi3OK);
      CYCLE(F.ExitInitializationMode(c) <= fmi3Warning);
      fmi3Boolean again, terminate, nominals, changed, defined = fmi3False;
      double t_event = 0, x[NX], dx[NX];
      CYCLE(F.UpdateDiscreteStates(c, &again, &terminate, &nominals, &changed, &defined, &t_event) == fmi3OK);
      CYCLE(defined && t_event > 0);
      CYCLE(F.EnterContinuousTimeMode(c) == fmi3OK);
      CYCLE(F.GetContinuousStates(c, x, NX) == fmi3OK);
      for (int k = 1; k <= steps; k++) {
        CYCLE(F.GetContinuousStateDerivatives(c, dx, NX) == fmi3OK);
        for (int i = 0; i < NX; i++) x[i] += t_event / steps * dx[i];
        CYCLE(F.SetTime(c, t_event * k / steps) == fmi3OK);
        CYCLE(F.SetContinuousStates(c, x, NX) == fmi3OK);
      }
      CYCLE(F.EnterEventMode(c) == fmi3OK);
      CYCLE(F.UpdateDiscreteStates(c, &again, &terminate, &nominals, &changed, &defined, &t_event) == fmi3OK);
      CYCLE(F.Terminate(c) == fmi3OK);
      F.FreeInstance(c);
      continue;
    }
    fmi3Instance c = F.InstantiateCoSimulation("cycle", token, NULL, fmi3False, fmi3False, fmi3False, fmi3False,
                                               NULL, 0, (fmi3InstanceEnvironment) "cycle", logger, NULL);
    CYCLE(c != NULL);
    CYCLE(F.EnterInitializationMode(c, fmi3False, 0, 0, fmi3True, 1.0) == fmi3OK);
    CYCLE(F.ExitInitializationMode(c) <= fmi3Warning);
    CYCLE((P.full ? F.SetFloat64(c, VR_CMD, 6, w, 6) : F.SetFloat64(c, &P.in, 1, &P.in_value, 1)) == fmi3OK);
    for (int k = 0; k < steps; k++) {
      fmi3Boolean event, terminate, early;
      double last;
      CYCLE(F.DoStep(c, k * 1e-3, 1e-3, fmi3True, &event, &terminate, &early, &last) == fmi3OK);
    }
    CYCLE(F.Terminate(c) == fmi3OK);
    F.FreeInstance(c);
  }
  return 0;
}

/* ---------------------------------------------------------------- derivatives */

/* Whether b equals a to 1e-12 relative to `scale` (exactly, if scale is 0). */
static int close(double a, double b, double scale) {
  return scale == 0 ? a == b : fabs(a - b) <= 1e-12 * scale;
}

#define MAX_UNKNOWNS 8
#define MAX_KNOWNS 8

/* The Jacobian of `unknowns` with respect to `knowns`, one directional
   derivative per known; then the adjoint derivative along each unit seed
   (a row of it) and along a weighted seed, and the directional derivative
   along a seed of all knowns at once, each against the Jacobian. Returns
   how many of its entries are nonzero. */
static int check_derivatives(fmi3Instance c, const char *where, const fmi3ValueReference *unknowns, size_t nu,
                             const fmi3ValueReference *knowns, size_t nk) {
  double jac[MAX_UNKNOWNS][MAX_KNOWNS], column[MAX_UNKNOWNS], row[MAX_KNOWNS], one = 1.0;
  int nonzero = 0, bad = 0;
  for (size_t j = 0; j < nk; j++) {
    CALL(GetDirectionalDerivative, (c, unknowns, nu, &knowns[j], 1, &one, 1, column, nu), OK);
    for (size_t i = 0; i < nu; i++) {
      jac[i][j] = column[i];
      nonzero += column[i] != 0;
    }
  }
  /* Rows: the adjoint along each unit seed is the transposed column. */
  for (size_t i = 0; i < nu; i++) {
    double seed[MAX_UNKNOWNS] = {0};
    seed[i] = 1.0;
    CALL(GetAdjointDerivative, (c, unknowns, nu, knowns, nk, seed, nu, row, nk), OK);
    for (size_t j = 0; j < nk; j++)
      if (!close(row[j], jac[i][j], fabs(jac[i][j]))) {
        bad++;
        fprintf(stderr, "MISMATCH (%s): adjoint[%zu] along e_%zu = %.17g, but d(unknown %u)/d(known %u) = %.17g\n",
                where, j, i, row[j], unknowns[i], knowns[j], jac[i][j]);
      }
  }
  /* A weighted seed: w^T J. */
  double w[MAX_UNKNOWNS] = {0};
  for (size_t i = 0; i < nu; i++) w[i] = 0.5 + 0.25 * (double)i * ((i % 2) ? -1 : 1);
  CALL(GetAdjointDerivative, (c, unknowns, nu, knowns, nk, w, nu, row, nk), OK);
  for (size_t j = 0; j < nk; j++) {
    double sum = 0, scale = 0;
    for (size_t i = 0; i < nu; i++) {
      sum += w[i] * jac[i][j];
      scale += fabs(w[i] * jac[i][j]);
    }
    if (!close(row[j], sum, scale)) {
      bad++;
      fprintf(stderr, "MISMATCH (%s): weighted adjoint[%zu] = %.17g, w^T J = %.17g\n", where, j, row[j], sum);
    }
  }
  /* All knowns at once: J v. */
  double v[MAX_KNOWNS] = {0};
  for (size_t j = 0; j < nk; j++) v[j] = 1.0 - 0.3 * (double)j;
  CALL(GetDirectionalDerivative, (c, unknowns, nu, knowns, nk, v, nk, column, nu), OK);
  for (size_t i = 0; i < nu; i++) {
    double sum = 0, scale = 0;
    for (size_t j = 0; j < nk; j++) {
      sum += jac[i][j] * v[j];
      scale += fabs(jac[i][j] * v[j]);
    }
    if (!close(column[i], sum, scale)) {
      bad++;
      fprintf(stderr, "MISMATCH (%s): directional[%zu] along v = %.17g, J v = %.17g\n", where, i, column[i], sum);
    }
  }
  TRUE_OR_FAIL("fmi3GetAdjointDerivative is the transposed directional derivative", bad == 0);
  printf("derivatives (%s): %zu x %zu, %d nonzero, %d mismatches\n", where, nu, nk, nonzero, bad);
  return nonzero;
}

/* ---------------------------------------------------------------- refused calls */

/* What this FMU does not offer, each refused with fmi3Error and a message
   naming the function; an empty list of value references is accepted. */
static void refused(fmi3Instance c) {
  const fmi3ValueReference vr[1] = {P.full ? VR_Z : P.out};
  fmi3Float32 f32[1] = {1};
  fmi3Int8 i8[1] = {1};
  fmi3UInt8 u8[1] = {1};
  fmi3Int16 i16[1] = {1};
  fmi3UInt16 u16[1] = {1};
  fmi3UInt32 u32[1] = {1};
  fmi3Int64 i64[1] = {1};
  fmi3UInt64 u64[1] = {1}, resolutions[1] = {1};
  fmi3String str[1] = {"x"};
  fmi3Byte byte = 7;
  fmi3Binary bin[1] = {&byte};
  size_t sizes[1] = {1};
  fmi3Clock clk[1] = {fmi3True};
  fmi3Float64 f64[1] = {1};
  fmi3IntervalQualifier qualifiers[1];

  CALL(GetFloat32, (c, vr, 1, f32, 1), ERR);
  CALL(SetFloat32, (c, vr, 1, f32, 1), ERR);
  CALL(GetInt8, (c, vr, 1, i8, 1), ERR);
  CALL(SetInt8, (c, vr, 1, i8, 1), ERR);
  CALL(GetUInt8, (c, vr, 1, u8, 1), ERR);
  CALL(SetUInt8, (c, vr, 1, u8, 1), ERR);
  CALL(GetInt16, (c, vr, 1, i16, 1), ERR);
  CALL(SetInt16, (c, vr, 1, i16, 1), ERR);
  CALL(GetUInt16, (c, vr, 1, u16, 1), ERR);
  CALL(SetUInt16, (c, vr, 1, u16, 1), ERR);
  CALL(GetUInt32, (c, vr, 1, u32, 1), ERR);
  CALL(SetUInt32, (c, vr, 1, u32, 1), ERR);
  CALL(GetInt64, (c, vr, 1, i64, 1), ERR);
  CALL(SetInt64, (c, vr, 1, i64, 1), ERR);
  CALL(GetUInt64, (c, vr, 1, u64, 1), ERR);
  CALL(SetUInt64, (c, vr, 1, u64, 1), ERR);
  CALL(GetString, (c, vr, 1, str, 1), ERR);
  CALL(SetString, (c, vr, 1, str, 1), ERR);
  CALL(GetBinary, (c, vr, 1, sizes, bin, 1), ERR);
  CALL(SetBinary, (c, vr, 1, sizes, bin, 1), ERR);
  /* No variables of a type, no references: nothing to do. */
  CALL(GetString, (c, NULL, 0, str, 0), OK);
  CALL(SetInt64, (c, NULL, 0, i64, 0), OK);

  CALL(GetClock, (c, vr, 1, clk), ERR);
  CALL(SetClock, (c, vr, 1, clk), ERR);
  CALL(GetIntervalDecimal, (c, vr, 1, f64, qualifiers), ERR);
  CALL(GetIntervalFraction, (c, vr, 1, u64, resolutions, qualifiers), ERR);
  CALL(GetShiftDecimal, (c, vr, 1, f64), ERR);
  CALL(GetShiftFraction, (c, vr, 1, u64, resolutions), ERR);
  CALL(SetIntervalDecimal, (c, vr, 1, f64), ERR);
  CALL(SetIntervalFraction, (c, vr, 1, u64, resolutions), ERR);
  CALL(SetShiftDecimal, (c, vr, 1, f64), ERR);
  CALL(SetShiftFraction, (c, vr, 1, u64, resolutions), ERR);

  size_t n = 0, element[1], independent_element[1];
  fmi3ValueReference independents[1];
  fmi3DependencyKind kinds[1];
  CALL(GetNumberOfVariableDependencies, (c, vr[0], &n), ERR);
  CALL(GetVariableDependencies, (c, vr[0], element, independents, independent_element, kinds, 1), ERR);

  CALL(EnterConfigurationMode, (c), ERR);
  CALL(ExitConfigurationMode, (c), ERR);
  CALL(ActivateModelPartition, (c, 0, 0.0), ERR);

  int before = messages[fmi3Error];
  refused_instantiation("fmi3InstantiateScheduledExecution",
                        F.InstantiateScheduledExecution("se", token, NULL, fmi3False, fmi3False,
                                                        (fmi3InstanceEnvironment) "se", logger, NULL, NULL, NULL),
                        before);
}

/* Every function that takes an instance, with NULL: fmi3Error, nothing logged. */
static void null_instance(void) {
  const fmi3ValueReference vr[1] = {P.full ? VR_Z : P.out};
  double x[NX] = {0}, one = 1.0, d = 0;
  fmi3Int32 i32[1] = {0}, order[1] = {1};
  fmi3Boolean b = fmi3False, b2, b3, b4, b5, b6;
  fmi3FMUState s = NULL;
  fmi3Byte bytes[8] = {0};
  size_t n = 0;
  fmi3UInt64 u64[1];
  NULL_CALL(SetDebugLogging, (NULL, fmi3True, 0, NULL));
  NULL_CALL(EnterInitializationMode, (NULL, fmi3False, 0, 0, fmi3False, 0));
  NULL_CALL(ExitInitializationMode, (NULL));
  NULL_CALL(EnterEventMode, (NULL));
  NULL_CALL(Terminate, (NULL));
  NULL_CALL(Reset, (NULL));
  NULL_CALL(GetFloat64, (NULL, vr, 1, x, 1));
  NULL_CALL(SetFloat64, (NULL, vr, 1, x, 1));
  NULL_CALL(GetInt32, (NULL, vr, 1, i32, 1));
  NULL_CALL(SetInt32, (NULL, vr, 1, i32, 1));
  NULL_CALL(GetBoolean, (NULL, vr, 1, &b, 1));
  NULL_CALL(SetBoolean, (NULL, vr, 1, &b, 1));
  NULL_CALL(GetUInt64, (NULL, vr, 1, u64, 1));
  NULL_CALL(GetClock, (NULL, vr, 1, &b));
  NULL_CALL(GetShiftFraction, (NULL, vr, 1, u64, u64));
  NULL_CALL(GetNumberOfVariableDependencies, (NULL, vr[0], &n));
  NULL_CALL(GetFMUState, (NULL, &s));
  NULL_CALL(SetFMUState, (NULL, s));
  NULL_CALL(FreeFMUState, (NULL, &s));
  NULL_CALL(SerializedFMUStateSize, (NULL, s, &n));
  NULL_CALL(SerializeFMUState, (NULL, s, bytes, sizeof bytes));
  NULL_CALL(DeserializeFMUState, (NULL, bytes, sizeof bytes, &s));
  NULL_CALL(GetDirectionalDerivative, (NULL, vr, 1, vr, 1, &one, 1, &d, 1));
  NULL_CALL(GetAdjointDerivative, (NULL, vr, 1, vr, 1, &one, 1, &d, 1));
  NULL_CALL(EnterConfigurationMode, (NULL));
  NULL_CALL(ExitConfigurationMode, (NULL));
  NULL_CALL(EvaluateDiscreteStates, (NULL));
  NULL_CALL(UpdateDiscreteStates, (NULL, &b, &b2, &b3, &b4, &b5, &d));
  NULL_CALL(EnterContinuousTimeMode, (NULL));
  NULL_CALL(CompletedIntegratorStep, (NULL, fmi3False, &b, &b2));
  NULL_CALL(SetTime, (NULL, 0.0));
  NULL_CALL(SetContinuousStates, (NULL, x, NX));
  NULL_CALL(GetContinuousStateDerivatives, (NULL, x, NX));
  NULL_CALL(GetEventIndicators, (NULL, x, NZ));
  NULL_CALL(GetContinuousStates, (NULL, x, NX));
  NULL_CALL(GetNominalsOfContinuousStates, (NULL, x, NX));
  NULL_CALL(GetNumberOfEventIndicators, (NULL, &n));
  NULL_CALL(GetNumberOfContinuousStates, (NULL, &n));
  NULL_CALL(EnterStepMode, (NULL));
  NULL_CALL(GetOutputDerivatives, (NULL, vr, 1, order, x, 1));
  NULL_CALL(DoStep, (NULL, 0.0, 0.01, fmi3False, &b, &b2, &b6, &d));
  NULL_CALL(ActivateModelPartition, (NULL, 0, 0.0));
  int before = all_messages();
  F.FreeInstance(NULL);
  TRUE_OR_FAIL("fmi3FreeInstance(NULL) is a no-op", all_messages() == before);
}

/* ---------------------------------------------------------------- (b) Co-Simulation */

static void co_simulation(void) {
  fmi3Instance c = cs_instance("cs");
  guard(c);
  CALL(SetDebugLogging, (c, fmi3False, 0, NULL), OK);
  const fmi3String categories[] = {"logStatusError", "logStatusWarning"};
  CALL(SetDebugLogging, (c, fmi3True, 2, categories), OK);
  double z0 = 1.0, start = NAN;
  if (P.full) {
    CALL(GetFloat64, (c, &VR_Z0, 1, &start, 1), OK); /* a start value, in Instantiated */
    CALL(SetFloat64, (c, &VR_Z0, 1, &z0, 1), OK);
  }
  CALL(EnterInitializationMode, (c, fmi3True, 1e-6, 0.0, fmi3True, 10.0), OK);
  /* Co-Simulation has no Event Mode here: refused, the instance stays in Initialization Mode. */
  CALL(EnterStepMode, (c), ERR);
  fmi3Int32 mode = 1; /* attitude and altitude set points: the internal controller */
  fmi3Boolean ground = fmi3True;
  double z_ref = 2.0;
  if (P.full) {
    CALL(SetInt32, (c, &VR_CONTROL_MODE, 1, &mode, 1), OK);
    CALL(SetBoolean, (c, &VR_GROUND, 1, &ground, 1), OK);
    CALL(SetFloat64, (c, &VR_Z_REF, 1, &z_ref, 1), OK);
    CALL(SetFloat64, (c, VR_EXTRAS, 6, EXTRAS, 6), OK);
    fmi3Int32 mode_back = -1;
    fmi3Boolean ground_back = fmi3False;
    CALL(GetInt32, (c, &VR_CONTROL_MODE, 1, &mode_back, 1), OK);
    CALL(GetBoolean, (c, &VR_GROUND, 1, &ground_back, 1), OK);
    TRUE_OR_FAIL("Int32 and Boolean read back", mode_back == 1 && ground_back == fmi3True);
  }
  CALL(ExitInitializationMode, (c), OK | WARN);
  double t = 0;
  if (P.full) {
    step(c, &t, 100); /* 1 s toward z_ref */
    double z = get_float64(c, VR_Z);
    printf("z after 1 s of the internal controller: %.6f (z0 %g, z_ref %g)\n", z, z0, z_ref);
    TRUE_OR_FAIL("the internal controller climbs toward z_ref", z > z0 && z < z_ref + 0.5);
  } else {
    CALL(SetFloat64, (c, &P.in, 1, &P.in_value, 1), OK);
    step(c, &t, 10);
  }

  /* Save, continue, restore, continue again: bit for bit the same. */
  fmi3FMUState s = NULL;
  CALL(GetFMUState, (c, &s), OK);
  TRUE_OR_FAIL("fmi3GetFMUState wrote a state", s != NULL);
  double t_saved = t, y_saved = get_float64(c, P.out);
  step(c, &t, 20);
  double y_a = get_float64(c, P.out);
  CALL(SetFMUState, (c, s), OK);
  TRUE_OR_FAIL("restored output", get_float64(c, P.out) == y_saved);
  t = t_saved;
  step(c, &t, 20);
  TRUE_OR_FAIL("repeated continuation is bit-identical", get_float64(c, P.out) == y_a);
  if (P.full) TRUE_OR_FAIL("the continuation moved", y_a != y_saved);
  /* In place: the same pointer comes back. */
  fmi3FMUState same = s;
  CALL(GetFMUState, (c, &same), OK);
  TRUE_OR_FAIL("fmi3GetFMUState reused *FMUState", same == s);

  size_t size = 0;
  CALL(SerializedFMUStateSize, (c, s, &size), OK);
  TRUE_OR_FAIL("serialized size is plausible", size > 24 && size < 65536);
  fmi3Byte *bytes = malloc(size);
  CALL(SerializeFMUState, (c, s, bytes, size), OK);
  CALL(SerializeFMUState, (c, s, bytes, size / 2), ERR);

  /* Deserialized into a fresh instance that was only instantiated. */
  fmi3Instance fresh = cs_instance("fresh");
  fmi3FMUState s2 = NULL;
  CALL(DeserializeFMUState, (fresh, bytes, size, &s2), OK);
  CALL(SetFMUState, (fresh, s2), OK);
  double t2 = t;
  step(fresh, &t2, 5);
  step(c, &t, 5);
  TRUE_OR_FAIL("deserialized continuation is bit-identical", get_float64(fresh, P.out) == get_float64(c, P.out));
  /* Bad bytes: refused with a message, *FMUState untouched. */
  fmi3FMUState untouched = NULL;
  bytes[size / 2] ^= 0x10;
  CALL(DeserializeFMUState, (fresh, bytes, size, &untouched), ERR);
  CALL(DeserializeFMUState, (fresh, bytes, 7, &untouched), ERR);
  TRUE_OR_FAIL("a failed deserialization leaves *FMUState", untouched == NULL);
  free(bytes);
  CALL(SetFMUState, (fresh, NULL), ERR);
  CALL(FreeFMUState, (fresh, &s2), OK);
  TRUE_OR_FAIL("fmi3FreeFMUState wrote NULL", s2 == NULL);
  CALL(FreeFMUState, (fresh, &s2), OK); /* NULL: nothing to do */
  /* FMI 3.0 (2.3): the refusals above left `fresh` in Terminated. */
  CALL(Terminate, (fresh), ERR);
  TRUE_OR_FAIL("after an fmi3Error the instance is in Terminated",
               strstr(last_message, "not allowed in state Terminated") != NULL);
  F.FreeInstance(fresh);

  /* Output derivatives; directional and adjoint derivatives along the inputs. */
  fmi3ValueReference refs[3] = {VR_Z, VR_VZ, VR_Z};
  fmi3Int32 order[3] = {1, 1, 1};
  double out[3];
  if (P.full) {
    CALL(GetOutputDerivatives, (c, refs, 3, order, out, 3), OK);
    TRUE_OR_FAIL("dz/dt is vz", out[0] == get_float64(c, VR_VZ) && out[2] == out[0]);
    order[1] = 2;
    CALL(GetOutputDerivatives, (c, refs, 3, order, out, 3), ERR);
    /* Along the inputs (in Co-Simulation the knowns are inputs). The
       internal controller sets the rotor speeds: the commands act on nothing. */
    const fmi3ValueReference unknowns[6] = {VR_DER_VX, VR_DER_VY, VR_DER_VZ, VR_DER_P, VR_AIRSPEED, VR_MOTOR_SPEED1};
    const fmi3ValueReference knowns[6] = {VR_WIND_X, VR_WIND_Y, VR_FORCE_EXT_Z, VR_TORQUE_EXT_X, VR_HEALTH1, VR_CMD[0]};
    int nonzero = check_derivatives(c, "Co-Simulation", unknowns, 6, knowns, 6);
    TRUE_OR_FAIL("the inputs' Jacobian has nonzero entries", nonzero >= 8);
  } else {
    /* maxOutputDerivativeOrder="0", providesDirectionalDerivative="false". */
    double one = 1.0, d = 0;
    CALL(GetOutputDerivatives, (c, &P.out, 1, order, out, 1), ERR);
    CALL(GetDirectionalDerivative, (c, &P.out, 1, &P.in, 1, &one, 1, &d, 1), ERR);
    CALL(GetAdjointDerivative, (c, &P.out, 1, &P.in, 1, &one, 1, &d, 1), ERR);
  }

  /* Error paths that format and log a message. */
  fmi3ValueReference bad = 99999;
  double nan = NAN;
  CALL(GetFloat64, (c, &bad, 1, out, 1), ERR);
  CALL(GetFloat64, (c, &P.out, 1, out, 2), ERR); /* nValues != nValueReferences */
  CALL(SetFloat64, (c, &P.in, 1, &nan, 1), ERR);
  if (P.full) CALL(SetFloat64, (c, &VR_MASS, 1, &z0, 1), ERR); /* fixed parameter after initialization */
  CALL(GetFloat64, (c, NULL, 3, out, 3), ERR);
  fmi3Boolean event, terminate, early;
  double last;
  CALL(DoStep, (c, t + 1.0, 0.01, fmi3True, &event, &terminate, &early, &last), ERR);
  CALL(DoStep, (c, t, -0.01, fmi3True, &event, &terminate, &early, &last), ERR);
  CALL(DoStep, (c, t, 0.01, fmi3True, NULL, &terminate, &early, &last), ERR);
  const fmi3String unknown_category[] = {"logNonsense"};
  CALL(SetDebugLogging, (c, fmi3True, 1, unknown_category), ERR);
  int before = messages[fmi3Error];
  refused_instantiation("fmi3InstantiateCoSimulation",
                        F.InstantiateCoSimulation("x", "{wrong}", NULL, fmi3False, fmi3False, fmi3False, fmi3False,
                                                  NULL, 0, (fmi3InstanceEnvironment) "x", logger, NULL),
                        before);
  before = messages[fmi3Error];
  refused_instantiation("fmi3InstantiateCoSimulation",
                        F.InstantiateCoSimulation("x", token, NULL, fmi3False, fmi3False, fmi3True, fmi3False,
                                                  NULL, 0, (fmi3InstanceEnvironment) "x", logger, NULL),
                        before);
  before = messages[fmi3Error];
  refused_instantiation("fmi3InstantiateCoSimulation",
                        F.InstantiateCoSimulation("", token, NULL, fmi3False, fmi3False, fmi3False, fmi3False,
                                                  NULL, 0, (fmi3InstanceEnvironment) "x", logger, NULL),
                        before);
  /* The Model Exchange functions, on a Co-Simulation instance. */
  double x[NX];
  size_t n = 0;
  fmi3Boolean b1, b2, b3, b4, b5;
  CALL(EnterEventMode, (c), ERR);
  CALL(EvaluateDiscreteStates, (c), ERR);
  CALL(UpdateDiscreteStates, (c, &b1, &b2, &b3, &b4, &b5, &last), ERR);
  CALL(EnterContinuousTimeMode, (c), ERR);
  CALL(CompletedIntegratorStep, (c, fmi3False, &b1, &b2), ERR);
  CALL(SetTime, (c, t), ERR);
  CALL(SetContinuousStates, (c, x, NX), ERR);
  CALL(GetContinuousStateDerivatives, (c, x, NX), ERR);
  CALL(GetEventIndicators, (c, x, NZ), ERR);
  CALL(GetContinuousStates, (c, x, NX), ERR);
  CALL(GetNominalsOfContinuousStates, (c, x, NX), ERR);
  CALL(GetNumberOfEventIndicators, (c, &n), ERR);
  CALL(GetNumberOfContinuousStates, (c, &n), ERR);

  refused(c);

  CALL(FreeFMUState, (c, &s), OK);
  CALL(Terminate, (c), OK);
  CALL(DoStep, (c, t, 0.01, fmi3True, &event, &terminate, &early, &last), ERR); /* after Terminate */
  CALL(Reset, (c), OK);
  /* After Reset the instance runs again from the start. */
  CALL(EnterInitializationMode, (c, fmi3False, 0, 0.0, fmi3False, 0), OK);
  CALL(ExitInitializationMode, (c), OK | WARN);
  t = 0;
  step(c, &t, 3);
  CALL(Terminate, (c), OK);
  unguard();
  F.FreeInstance(c);
  printf("fmi3FreeInstance done\n");
}

/* ---------------------------------------------------------------- (b) Model Exchange */

static void model_exchange(void) {
  if (!P.full) {
    /* A Co-Simulation-only FMU refuses Model Exchange with a message. */
    int before = messages[fmi3Error];
    refused_instantiation("fmi3InstantiateModelExchange",
                          F.InstantiateModelExchange("me", token, NULL, fmi3False, fmi3False,
                                                     (fmi3InstanceEnvironment) "me", logger),
                          before);
    return;
  }
  fmi3Instance c = me_instance("me", fmi3True);
  guard(c);
  TRUE_OR_FAIL("fmi3InstantiateModelExchange gave an instance", c != NULL);
  size_t nx = 0, nz = 0;
  CALL(GetNumberOfContinuousStates, (c, &nx), OK);
  CALL(GetNumberOfEventIndicators, (c, &nz), OK);
  TRUE_OR_FAIL("19 states, 1 event indicator", nx == NX && nz == NZ);
  double x_nominal[NX];
  CALL(GetNominalsOfContinuousStates, (c, x_nominal, NX), OK | ERR);
  double z0 = 1.0; /* in the air, so that the rigid body's derivatives are not held at 0 */
  CALL(SetFloat64, (c, &VR_Z0, 1, &z0, 1), OK);
  CALL(EnterInitializationMode, (c, fmi3False, 0, 0.0, fmi3True, 1.0), OK);
  fmi3Int32 mode = 1; /* attitude control: controller samples are time events */
  CALL(SetInt32, (c, &VR_CONTROL_MODE, 1, &mode, 1), OK);
  double z_ref = 2.0;
  CALL(SetFloat64, (c, &VR_Z_REF, 1, &z_ref, 1), OK);
  CALL(SetFloat64, (c, VR_EXTRAS, 6, EXTRAS, 6), OK);
  CALL(ExitInitializationMode, (c), OK | WARN); /* into Event Mode */

  fmi3Boolean changed, time_defined = fmi3False;
  double next_time = 0;
  event_iteration(c, &changed, &time_defined, &next_time);
  TRUE_OR_FAIL("a time event is announced", time_defined && next_time > 0);
  CALL(EvaluateDiscreteStates, (c), ERR); /* not provided */
  CALL(EnterContinuousTimeMode, (c), OK);
  double x[NX], dx[NX], z[NZ];
  CALL(GetContinuousStates, (c, x, NX), OK);
  CALL(GetNominalsOfContinuousStates, (c, x_nominal, NX), OK);
  CALL(GetContinuousStateDerivatives, (c, dx, NX), OK);
  CALL(GetEventIndicators, (c, z, NZ), OK);

  /* Explicit Euler through a few controller samples (time events). */
  double t = 0, h = 2.5e-4;
  int events = 0;
  for (int k = 0; k < 40; k++) {
    double t_next = t + h;
    int time_event = time_defined && t_next >= next_time;
    if (time_event) t_next = next_time;
    for (int i = 0; i < NX; i++) x[i] += (t_next - t) * dx[i];
    t = t_next;
    CALL(SetTime, (c, t), OK);
    CALL(SetContinuousStates, (c, x, NX), OK);
    CALL(GetContinuousStateDerivatives, (c, dx, NX), OK);
    CALL(GetEventIndicators, (c, z, NZ), OK);
    fmi3Boolean enter = fmi3True, terminate = fmi3True;
    CALL(CompletedIntegratorStep, (c, fmi3True, &enter, &terminate), OK);
    if (terminate) { failures++; fprintf(stderr, "UNEXPECTED: terminateSimulation at %g\n", t); }
    if (time_event || enter) {
      events++;
      CALL(EnterEventMode, (c), OK);
      event_iteration(c, &changed, &time_defined, &next_time);
      if (changed) CALL(GetContinuousStates, (c, x, NX), OK);
      CALL(EnterContinuousTimeMode, (c), OK);
      CALL(GetContinuousStateDerivatives, (c, dx, NX), OK);
    }
  }
  TRUE_OR_FAIL("time events happened", events >= 5);

  /* FMU state of a Model Exchange instance. */
  fmi3FMUState s = NULL;
  CALL(GetFMUState, (c, &s), OK);
  double x_saved[NX], x_now[NX];
  CALL(GetContinuousStates, (c, x_saved, NX), OK);
  for (int i = 0; i < NX; i++) x[i] += 0.1;
  CALL(SetContinuousStates, (c, x, NX), OK);
  CALL(SetFMUState, (c, s), OK);
  CALL(GetContinuousStates, (c, x_now, NX), OK);
  TRUE_OR_FAIL("ME states restored", memcmp(x_now, x_saved, sizeof x_now) == 0);
  size_t size = 0;
  CALL(SerializedFMUStateSize, (c, s, &size), OK);
  fmi3Byte *bytes = malloc(size);
  CALL(SerializeFMUState, (c, s, bytes, size), OK);
  CALL(DeserializeFMUState, (c, bytes, size, &s), OK); /* in place */
  free(bytes);
  /* An ME state does not go into a CS instance. */
  fmi3Instance cs = cs_instance("cs-for-me-state");
  CALL(SetFMUState, (cs, s), ERR);
  F.FreeInstance(cs);
  CALL(FreeFMUState, (c, &s), OK);

  /* Derivatives against states and inputs, in Continuous-Time Mode, at a
     point away from hover: tilted, moving through wind, rotors spinning. */
  double point[NX] = {1, -2, 3, 3, -2, 1, 0.9, 0.2, -0.3, 0.25, 0.2, -0.1, 0.3, 400, 420, 440, 410, 430, 450};
  double norm = sqrt(point[6] * point[6] + point[7] * point[7] + point[8] * point[8] + point[9] * point[9]);
  for (int i = 6; i < 10; i++) point[i] /= norm;
  CALL(SetContinuousStates, (c, point, NX), OK);
  const double wind[2] = {2.0, 1.0};
  const fmi3ValueReference wind_vr[2] = {VR_WIND_X, VR_WIND_Y};
  CALL(SetFloat64, (c, wind_vr, 2, wind, 2), OK);
  const fmi3ValueReference unknowns[7] = {VR_DER_VX, VR_DER_VY, VR_DER_VZ, VR_DER_P,
                                          VR_DER_MOTOR1, VR_AIRSPEED, VR_Z};
  const fmi3ValueReference knowns[7] = {VR_VX, VR_Q1, VR_P, VR_MOTOR_STATE1, VR_WIND_X, VR_TORQUE_EXT_X, VR_Z};
  int nonzero = check_derivatives(c, "Model Exchange", unknowns, 7, knowns, 7);
  TRUE_OR_FAIL("the Jacobian has nonzero entries", nonzero >= 15);
  double one = 1.0, d = 0;
  fmi3ValueReference mode_vr = VR_MASS; /* a parameter: no derivative */
  CALL(GetDirectionalDerivative, (c, &VR_DER_VZ, 1, &mode_vr, 1, &one, 1, &d, 1), ERR);
  CALL(GetAdjointDerivative, (c, &VR_DER_VZ, 1, knowns, 2, &one, 1, x, 1), ERR); /* nSensitivity != nKnowns */

  /* Error paths of the ME functions. */
  double nan = NAN;
  CALL(GetContinuousStateDerivatives, (c, dx, NX - 1), ERR);
  CALL(GetEventIndicators, (c, z, 2), ERR);
  CALL(SetTime, (c, nan), ERR);
  x[3] = nan;
  CALL(SetContinuousStates, (c, x, NX), ERR);
  fmi3Boolean b1, b2, b3, b4, b5;
  CALL(UpdateDiscreteStates, (c, &b1, &b2, &b3, &b4, &b5, &d), ERR); /* not in Continuous-Time Mode */
  CALL(DoStep, (c, t, 0.01, fmi3True, &b1, &b2, &b3, &d), ERR);   /* Co-Simulation only */
  fmi3Int32 order[1] = {1};
  CALL(GetOutputDerivatives, (c, &VR_Z, 1, order, &d, 1), ERR);
  CALL(EnterStepMode, (c), ERR);

  CALL(EnterEventMode, (c), OK);
  CALL(Terminate, (c), OK); /* from Event Mode */
  CALL(GetContinuousStates, (c, x, NX), OK);
  CALL(Reset, (c), OK);
  unguard();
  F.FreeInstance(c);
}

int main(int argc, char **argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: every_function3 <library.so> <instantiationToken> [cycles] [steps] "
                    "[cs-only <output vr> <input vr> <input value>]\n");
    return 1;
  }
  token = argv[2];
  int cycles = argc > 3 ? atoi(argv[3]) : 10000;
  int steps = argc > 4 ? atoi(argv[4]) : 3;
  P.full = 1;
  P.out = VR_Z;
  P.in = VR_CMD[0];
  P.in_value = 300;
  if (argc > 5) {
    if (argc != 9 || strcmp(argv[5], "cs-only") != 0) { fprintf(stderr, "bad arguments\n"); return 1; }
    P.full = 0;
    P.out = (fmi3ValueReference)strtoul(argv[6], NULL, 10);
    P.in = (fmi3ValueReference)strtoul(argv[7], NULL, 10);
    P.in_value = strtod(argv[8], NULL);
  }
  quiet = getenv("EVERY_FUNCTION_QUIET") != NULL;
  void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
  if (!lib) { fprintf(stderr, "%s\n", dlerror()); return 2; }
  int found = load(lib);
  if (found != 75) { dlclose(lib); return 2; }
  printf("functions: %d\n", found);
  printf("fmi3GetVersion %s\n", F.GetVersion());
  if (strcmp(F.GetVersion(), "3.0") != 0) failures++;

  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  int rc = cycles_run(cycles, steps);
  clock_gettime(CLOCK_MONOTONIC, &t1);
  if (rc) { fprintf(stderr, "a cycle failed (last message: %s)\n", last_message); dlclose(lib); return rc; }
  printf("cycles: %d x %d steps in %.3f s\n", cycles, steps,
         (t1.tv_sec - t0.tv_sec) + 1e-9 * (t1.tv_nsec - t0.tv_nsec));

  co_simulation();
  model_exchange();
  null_instance();
  printf("checked: %d, failures: %d, messages: ok %d, warning %d, discard %d, error %d, fatal %d\n", checked,
         failures, messages[0], messages[1], messages[2], messages[3], messages[4]);
  dlclose(lib);
  return failures || messages[fmi3Fatal] ? 5 : 0;
}

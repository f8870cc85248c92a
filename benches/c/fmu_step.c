/* Cost of one fmi2DoStep of 1 ms through the C boundary, as an importer sees it:
   dlopen the FMU's library, instantiate, initialize, then time steps of 1 ms.

   Cases (all airborne, see below):
     mode0_off  open loop (control_mode 0, hover rotor speeds in), extras off
     mode2_off  closed loop (control_mode 2, cascaded PID + physics, position
                set point 10 m, 5 m away), extras off
     mode0_on   mode 0 with every effect beyond the paper on
     mode2_on   mode 2 with every effect beyond the paper on
   "Extras on": motor lag (time constants 0.0125 s up, 0.025 s down, the
   rotor speeds become states), body drag (Cd 0.05, 0.05, 0.1) and rotor drag
   (8.06428e-5) in a 5 m/s wind along x, an external force (0.5, -0.3, 1) N and
   torque (0.01, -0.02, 0.005) N m, rotor 1 at health 0.7, and the IMU at
   250 Hz with noise, bias random walks and turn-on biases (Gazebo's defaults).
   "Extras off": the library's defaults (every one of those off).

   Every case stays airborne, since a vehicle held by the ground stops costing
   physics: it starts at z = 100 m (ground at z = 0), and its state is put back
   to the one after initialization (fmi2SetFMUstate, outside the timed region)
   every BLOCK steps, so that an open-loop vehicle, which drifts or tumbles,
   never gets near the ground; z is read after every block and the run fails
   if it is not above 50 m. Every fmi2DoStep must return fmi2OK.

   Variables are looked up by name in the model description given on the
   command line (value references, types and the GUID), so the harness runs
   the library of any version with its own modelDescription.xml. A model
   description without the extras' variables (an older library) runs the
   extras-off cases only.

   A repetition times `steps` steps of every selected case, block by block
   with the cases in turn (interleaved, so that a change in the machine's load
   hits all of them alike); each case prints the median of the repetitions' ns
   per step, and a line "runs <case>: ..." with every repetition's.

   Under callgrind, count instructions per step of one case with
     valgrind --tool=callgrind --toggle-collect=fmi2DoStep ./fmu_step lib.so md.xml
       --case mode0_off --steps 20000 --repeats 1
   (Ir collected divided by the steps).

   Build: gcc -O2 -o fmu_step fmu_step.c -ldl -I<FMI 2.0 headers>
   Usage: fmu_step <library.so> <modelDescription.xml> [--steps N] [--repeats R]
                   [--case NAME]...
   Output: a line "skipped <case> ..." for each case the model description
   cannot run, then per case "<case> <median> ns/step ..." and
   "runs <case>: <ns per step of each repetition>". */
#define _POSIX_C_SOURCE 199309L
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fmi2Functions.h"

enum { BLOCK = 1000, MAX_VARS = 1024, MAX_REPEATS = 101, CASES = 4 };

static const double Z0 = 100.0, Z_MIN = 50.0, HOVER = 279.8; /* rad/s, paper airframe with g = 9.98 */

/* ---- the model description: name -> (type, value reference) ---- */

typedef struct {
  char name[96];
  char type; /* 'R'eal, 'I'nteger, 'B'oolean, '?' */
  fmi2ValueReference vr;
} Var;

static Var vars[MAX_VARS];
static int var_count;
static char guid[128];

static int attribute(const char *tag, const char *end, const char *key, char *out, size_t size) {
  char pattern[64];
  snprintf(pattern, sizeof pattern, " %s=\"", key);
  const char *p = strstr(tag, pattern);
  if (!p || p > end) return 0;
  p += strlen(pattern);
  const char *q = strchr(p, '"');
  if (!q || (size_t)(q - p) >= size) return 0;
  memcpy(out, p, q - p);
  out[q - p] = 0;
  return 1;
}

static int read_model_description(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return 0;
  fseek(f, 0, SEEK_END);
  long size = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *xml = malloc(size + 1);
  if (!xml || fread(xml, 1, size, f) != (size_t)size) return 0;
  xml[size] = 0;
  fclose(f);
  const char *root = strstr(xml, "<fmiModelDescription");
  if (!root || !attribute(root, strchr(root, '>'), "guid", guid, sizeof guid)) return 0;
  for (const char *p = strstr(xml, "<ScalarVariable"); p && var_count < MAX_VARS; p = strstr(p + 1, "<ScalarVariable")) {
    const char *end = strchr(p, '>');
    char vr[32];
    Var *v = &vars[var_count];
    if (!end || !attribute(p, end, "name", v->name, sizeof v->name) || !attribute(p, end, "valueReference", vr, sizeof vr))
      continue;
    v->vr = (fmi2ValueReference)strtoul(vr, NULL, 10);
    const char *child = end + 1;
    while (*child == ' ' || *child == '\n' || *child == '\r' || *child == '\t') child++;
    v->type = !strncmp(child, "<Real", 5) ? 'R' : !strncmp(child, "<Integer", 8) ? 'I' : !strncmp(child, "<Boolean", 8) ? 'B' : '?';
    var_count++;
  }
  free(xml);
  return var_count > 0;
}

static const Var *find(const char *name) {
  for (int i = 0; i < var_count; i++)
    if (!strcmp(vars[i].name, name)) return &vars[i];
  return NULL;
}

/* ---- the cases ---- */

typedef struct {
  const char *name;
  double value;
} Setting;

/* Parameters, then inputs, of "extras on" (Integer: seed; all others Real). */
static const Setting EXTRAS[] = {
    {"motor_time_constant_up", 0.0125},
    {"motor_time_constant_down", 0.025},
    {"motor_speed0", HOVER},
    {"Cd_x", 0.05},
    {"Cd_y", 0.05},
    {"Cd_z", 0.1},
    {"rotor_drag_coefficient", 8.06428e-5},
    {"imu_period", 0.004},
    {"accel_noise_density", 4e-3},
    {"gyro_noise_density", 3.394e-4},
    {"accel_bias_random_walk", 6e-3},
    {"gyro_bias_random_walk", 3.8785e-5},
    {"accel_turn_on_bias", 0.196},
    {"gyro_turn_on_bias", 0.0087},
    {"seed", 7},
    {"wind_x", 5.0},
    {"wind_y", 0.0},
    {"wind_z", 0.0},
    {"force_ext_x", 0.5},
    {"force_ext_y", -0.3},
    {"force_ext_z", 1.0},
    {"torque_ext_x", 0.01},
    {"torque_ext_y", -0.02},
    {"torque_ext_z", 0.005},
    {"rotor_health[1]", 0.7},
};
enum { EXTRA_COUNT = sizeof EXTRAS / sizeof EXTRAS[0] };

typedef struct {
  const char *name, *label;
  int mode, extras;
} Case;

static const Case ALL[CASES] = {
    {"mode0_off", "open loop (control_mode 0), extras off", 0, 0},
    {"mode2_off", "closed loop (control_mode 2), extras off", 2, 0},
    {"mode0_on", "open loop (control_mode 0), all extras on", 0, 1},
    {"mode2_on", "closed loop (control_mode 2), all extras on", 2, 1},
};

static void logger(fmi2ComponentEnvironment e, fmi2String n, fmi2Status s, fmi2String c, fmi2String m, ...) {
  (void)e; (void)n; (void)s; (void)c; (void)m;
}

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec * 1e9 + t.tv_nsec;
}

static int by_value(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static fmi2InstantiateTYPE *Instantiate;
static fmi2SetupExperimentTYPE *SetupExperiment;
static fmi2EnterInitializationModeTYPE *EnterInitializationMode;
static fmi2ExitInitializationModeTYPE *ExitInitializationMode;
static fmi2SetRealTYPE *SetReal;
static fmi2GetRealTYPE *GetReal;
static fmi2SetIntegerTYPE *SetInteger;
static fmi2DoStepTYPE *DoStep;
static fmi2GetFMUstateTYPE *GetFMUstate;
static fmi2SetFMUstateTYPE *SetFMUstate;
static fmi2FreeFMUstateTYPE *FreeFMUstate;
static fmi2FreeInstanceTYPE *FreeInstance;

static int fail(const char *what, const char *detail) {
  fprintf(stderr, "fmu_step: %s%s%s\n", what, detail ? ": " : "", detail ? detail : "");
  return 0;
}

static int set(fmi2Component c, const char *name, char type, double value) {
  const Var *v = find(name);
  if (!v) return fail("no variable", name);
  if (v->type != type) return fail("unexpected type of", name);
  fmi2Status s;
  if (type == 'R') {
    s = SetReal(c, &v->vr, 1, &value);
  } else {
    fmi2Integer i = (fmi2Integer)value;
    s = SetInteger(c, &v->vr, 1, &i);
  }
  return s == fmi2OK ? 1 : fail("refused", name);
}

static int extras_available(void) {
  for (int i = 0; i < EXTRA_COUNT; i++)
    if (!find(EXTRAS[i].name)) return 0;
  return 1;
}

typedef struct {
  const Case *spec;
  fmi2Component c;
  fmi2FMUstate start;
  fmi2ValueReference z;
  double ns[MAX_REPEATS], z_min;
} Run;

static int setup(Run *run, fmi2CallbackFunctions *cb) {
  const Case *k = run->spec;
  fmi2Component c = Instantiate(k->name, fmi2CoSimulation, guid, "", cb, fmi2False, fmi2False);
  if (!c) return fail("fmi2Instantiate failed (GUID?)", guid);
  run->c = c;
  if (SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0) != fmi2OK || EnterInitializationMode(c) != fmi2OK)
    return fail("initialization refused", k->name);
  if (!set(c, "control_mode", 'I', k->mode) || !set(c, "g", 'R', 9.98) || !set(c, "z0", 'R', Z0)) return 0;
  for (int i = 0; k->extras && i < EXTRA_COUNT; i++)
    if (!set(c, EXTRAS[i].name, strcmp(EXTRAS[i].name, "seed") ? 'R' : 'I', EXTRAS[i].value)) return 0;
  if (ExitInitializationMode(c) > fmi2Warning) return fail("fmi2ExitInitializationMode failed", k->name);
  char name[32];
  for (int i = 1; k->mode == 0 && i <= 6; i++) {
    snprintf(name, sizeof name, "motor_speed_cmd[%d]", i);
    if (!set(c, name, 'R', HOVER)) return 0;
  }
  /* a position set point 10 m, 5 m away at the same height */
  if (k->mode == 2 && (!set(c, "x_ref", 'R', 10) || !set(c, "y_ref", 'R', 5) || !set(c, "z_ref", 'R', Z0))) return 0;
  const Var *z = find("z");
  if (!z || z->type != 'R') return fail("no variable", "z");
  run->z = z->vr;
  run->z_min = Z0;
  if (GetFMUstate(c, &run->start) != fmi2OK) return fail("fmi2GetFMUstate failed", k->name);
  return 1;
}

/* Nanoseconds of `n` steps from the start state; negative on failure. */
static double measure_block(Run *run, long n) {
  if (SetFMUstate(run->c, run->start) != fmi2OK) return fail("fmi2SetFMUstate failed", run->spec->name) - 1.0;
  fmi2Status status = fmi2OK;
  const double t0 = now();
  for (long k = 0; k < n; k++) status |= DoStep(run->c, k * 1e-3, 1e-3, fmi2True);
  const double elapsed = now() - t0;
  double z;
  if (status != fmi2OK) return fail("fmi2DoStep did not return fmi2OK", run->spec->name) - 1.0;
  if (GetReal(run->c, &run->z, 1, &z) != fmi2OK || !(z > Z_MIN))
    return fail("the vehicle left the air", run->spec->name) - 1.0;
  if (z < run->z_min) run->z_min = z;
  return elapsed;
}

int main(int argc, char **argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: %s <library.so> <modelDescription.xml> [--steps N] [--repeats R] [--case NAME]...\n", argv[0]);
    return 1;
  }
  long steps = 200000;
  int repeats = 11, selected[CASES] = {0}, any_selected = 0;
  for (int i = 3; i < argc; i++) {
    if (!strcmp(argv[i], "--steps") && i + 1 < argc) {
      steps = atol(argv[++i]);
    } else if (!strcmp(argv[i], "--repeats") && i + 1 < argc) {
      repeats = atoi(argv[++i]);
    } else if (!strcmp(argv[i], "--case") && i + 1 < argc) {
      int k = 0;
      for (i++; k < CASES && strcmp(ALL[k].name, argv[i]); k++) {}
      if (k == CASES) return fail("unknown case", argv[i]), 1;
      selected[k] = any_selected = 1;
    } else {
      return fail("unknown argument", argv[i]), 1;
    }
  }
  if (steps <= 0 || repeats < 1 || repeats > MAX_REPEATS) return fail("bad --steps or --repeats", NULL), 1;
  if (!read_model_description(argv[2])) return fail("cannot read the model description", argv[2]), 1;

  void *lib = dlopen(argv[1], RTLD_NOW);
  if (!lib) return fail("dlopen", dlerror()), 2;
#define LOAD(var, name) if (!(var = (name##TYPE *)dlsym(lib, #name))) return fail("missing", #name), 2;
  LOAD(Instantiate, fmi2Instantiate) LOAD(SetupExperiment, fmi2SetupExperiment)
  LOAD(EnterInitializationMode, fmi2EnterInitializationMode) LOAD(ExitInitializationMode, fmi2ExitInitializationMode)
  LOAD(SetReal, fmi2SetReal) LOAD(GetReal, fmi2GetReal) LOAD(SetInteger, fmi2SetInteger) LOAD(DoStep, fmi2DoStep)
  LOAD(GetFMUstate, fmi2GetFMUstate) LOAD(SetFMUstate, fmi2SetFMUstate) LOAD(FreeFMUstate, fmi2FreeFMUstate)
  LOAD(FreeInstance, fmi2FreeInstance)

  fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
  const int extras = extras_available();
  Run runs[CASES];
  int count = 0;
  printf("fmu_step: %s, GUID %s; %ld steps of 1 ms per case and repetition, %d repetitions; every case airborne "
         "(from z = %g m, state restored every %d steps, z checked > %g m)\n",
         argv[1], guid, steps, repeats, Z0, BLOCK, Z_MIN);
  for (int k = 0; k < CASES; k++) {
    if (any_selected && !selected[k]) continue;
    if (ALL[k].extras && !extras) {
      if (any_selected) return fail("the model description lacks the extras' variables for", ALL[k].name), 1;
      printf("skipped %s: the model description has no variables for the extras\n", ALL[k].name);
      continue;
    }
    runs[count] = (Run){.spec = &ALL[k]};
    if (!setup(&runs[count], &cb)) return 3;
    count++;
  }
  /* Block by block, the cases in turn: a change of the machine's load hits them all alike. */
  for (int r = 0; r < repeats; r++) {
    for (long done = 0; done < steps; done += BLOCK) {
      const long n = steps - done < BLOCK ? steps - done : BLOCK;
      for (int k = 0; k < count; k++) {
        const double elapsed = measure_block(&runs[k], n);
        if (elapsed < 0) return 4;
        runs[k].ns[r] += elapsed;
      }
    }
    for (int k = 0; k < count; k++) runs[k].ns[r] /= steps;
  }
  for (int k = 0; k < count; k++) {
    double sorted[MAX_REPEATS];
    memcpy(sorted, runs[k].ns, repeats * sizeof(double));
    qsort(sorted, repeats, sizeof(double), by_value);
    printf("%s %.1f ns/step median of %d (min %.1f, max %.1f; lowest z %.2f m): fmi2DoStep of 1 ms, %s\n",
           runs[k].spec->name, sorted[repeats / 2], repeats, sorted[0], sorted[repeats - 1], runs[k].z_min,
           runs[k].spec->label);
    printf("runs %s:", runs[k].spec->name);
    for (int r = 0; r < repeats; r++) printf(" %.1f", runs[k].ns[r]);
    printf("\n");
    FreeFMUstate(runs[k].c, &runs[k].start);
    FreeInstance(runs[k].c);
  }
  return 0;
}

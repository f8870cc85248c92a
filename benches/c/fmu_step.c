/* Cost of one fmi2DoStep of 1 ms through the C boundary, as an importer sees it:
   dlopen the FMU's library, instantiate, initialize, then time N steps in
   control_mode 0 (open loop, rotor speeds in) and in control_mode 2 (cascaded
   PID + physics). Prints ns per step. Build: gcc -O2 fmu_step.c -ldl
   Usage: fmu_step <library.so> <guid> [steps] */
#define _POSIX_C_SOURCE 199309L
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "fmi2Functions.h"

static void logger(fmi2ComponentEnvironment e, fmi2String n, fmi2Status s, fmi2String c, fmi2String m, ...) {
  (void)e; (void)n; (void)s; (void)c; (void)m;
}

#define LOAD(name) name##TYPE *name = (name##TYPE *)dlsym(lib, #name); if (!name) return 2;

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec * 1e9 + t.tv_nsec;
}

int main(int argc, char **argv) {
  if (argc < 3) return 1;
  long steps = argc > 3 ? atol(argv[3]) : 2000000;
  void *lib = dlopen(argv[1], RTLD_NOW);
  if (!lib) return 2;
  LOAD(fmi2Instantiate) LOAD(fmi2SetupExperiment) LOAD(fmi2EnterInitializationMode)
  LOAD(fmi2ExitInitializationMode) LOAD(fmi2SetReal) LOAD(fmi2SetInteger) LOAD(fmi2DoStep)
  LOAD(fmi2FreeInstance)
  fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
  const char *label[] = {"open loop (control_mode 0)", "closed loop (control_mode 2)"};
  for (int mode = 0; mode <= 2; mode += 2) {
    fmi2Component c = fmi2Instantiate("bench", fmi2CoSimulation, argv[2], "", &cb, fmi2False, fmi2False);
    if (!c) return 3;
    fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0);
    fmi2EnterInitializationMode(c);
    const fmi2ValueReference mode_vr = 0, g_vr = 201, z0_vr = 212;
    const fmi2Integer m = mode;
    const double g = 9.98, z0 = 5.0;
    fmi2SetInteger(c, &mode_vr, 1, &m);
    fmi2SetReal(c, &g_vr, 1, &g);
    fmi2SetReal(c, &z0_vr, 1, &z0);
    fmi2ExitInitializationMode(c);
    /* hover speeds in mode 0; a position set point (10, 5, 5) in mode 2 */
    const fmi2ValueReference cmd[6] = {100, 101, 102, 103, 104, 105}, ref[3] = {109, 110, 111};
    const double w[6] = {279.8, 279.8, 279.8, 279.8, 279.8, 279.8}, xyz[3] = {10, 5, 5};
    if (mode == 0) fmi2SetReal(c, cmd, 6, w); else fmi2SetReal(c, ref, 3, xyz);
    double t0 = now();
    for (long k = 0; k < steps; k++) fmi2DoStep(c, k * 1e-3, 1e-3, fmi2True);
    printf("fmi2DoStep of 1 ms, %s: %.1f ns/step\n", label[mode / 2], (now() - t0) / steps);
    fmi2FreeInstance(c);
  }
  return 0;
}

/* Loads the FMU's library with dlopen, as an importer does, and runs one
   instantiate -> initialize -> 1000 steps -> terminate -> free cycle (or as
   many cycles as argv[3] says), debug logging on in the first. Every call must
   return fmi2OK. Built against the official FMI 2.0 headers.
   Usage: harness <library.so> <guid> [cycles] */
#include <stdlib.h>

#include "fmi2_program.h"

int main(int argc, char **argv) {
  if (argc < 3) return 1;
  int cycles = argc > 3 ? atoi(argv[3]) : 1;
  void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
  if (!lib) { fprintf(stderr, "%s\n", dlerror()); return 2; }
  LOAD(fmi2Instantiate) LOAD(fmi2FreeInstance) LOAD(fmi2SetupExperiment)
  LOAD(fmi2EnterInitializationMode) LOAD(fmi2ExitInitializationMode) LOAD(fmi2SetReal)
  LOAD(fmi2GetReal) LOAD(fmi2DoStep) LOAD(fmi2Terminate)
  fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
  const fmi2ValueReference cmd[6] = {100, 101, 102, 103, 104, 105};
  const fmi2ValueReference z_ref = 3;
  double z = 0;
  for (int cycle = 0; cycle < cycles; cycle++) {
    fmi2Component c = fmi2Instantiate("harness", fmi2CoSimulation, argv[2], "", &callbacks, fmi2False,
                                     cycle == 0 ? fmi2True : fmi2False);
    if (!c) { fprintf(stderr, "instantiate failed\n"); return 4; }
    CHECK(fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2True, 1.0));
    CHECK(fmi2EnterInitializationMode(c));
    CHECK(fmi2ExitInitializationMode(c));
    double w[6] = {300, 300, 300, 300, 300, 300};
    CHECK(fmi2SetReal(c, cmd, 6, w));
    for (int k = 0; k < 1000; k++) CHECK(fmi2DoStep(c, k * 1e-3, 1e-3, fmi2True));
    CHECK(fmi2GetReal(c, &z_ref, 1, &z));
    CHECK(fmi2Terminate(c));
    fmi2FreeInstance(c);
  }
  printf("z = %.9f\n", z);
  dlclose(lib);
  return 0;
}

/* Flies one scenario through an FMU's library in Co-Simulation, as an
   importer on any platform does, and prints every recorded output at every
   communication point as exact hexadecimal floats ("%a"), so that the same
   flight on two platforms can be compared bit for bit. Built against the
   official FMI 2.0 headers, natively and for each foreign platform (under
   Wine with tests/c/windows/dlfcn.h).
   Usage: flight <library> <guid> <plan file>
   The plan file has one command a line (written by tests/python/platforms.py):
     real <vr> <value>        set before initialization (parameters, first inputs)
     integer <vr> <value>     likewise, for an Integer
     output <vr>              record this Real output, in this order
     step <h> <n>             n communication steps of h seconds
     at <k> <vr> <value>      set this Real input before step k (0-based; those
                              of step 0 in initialization mode, as fmpy does)
   Output: "t <hex> <hex> ..." after initialization and after every step. */
#include <stdlib.h>
#include <string.h>

#include "fmi2_program.h"

#define MAX_LINES 4096

struct command {
  char kind[8];
  long k;
  fmi2ValueReference vr;
  double value;
};

int main(int argc, char **argv) {
  if (argc != 4) { fprintf(stderr, "usage: flight <library> <guid> <plan file>\n"); return 1; }
  static struct command plan[MAX_LINES];
  static fmi2ValueReference outputs[MAX_LINES];
  static double values[MAX_LINES];
  int commands = 0, recorded = 0;
  double h = 0;
  long steps = 0;
  FILE *file = fopen(argv[3], "r");
  if (!file) { fprintf(stderr, "cannot open %s\n", argv[3]); return 1; }
  char line[256];
  while (fgets(line, sizeof line, file) && commands < MAX_LINES) {
    struct command *c = &plan[commands];
    unsigned vr;
    if (sscanf(line, "real %u %lf", &vr, &c->value) == 2) strcpy(c->kind, "real");
    else if (sscanf(line, "integer %u %lf", &vr, &c->value) == 2) strcpy(c->kind, "integer");
    else if (sscanf(line, "at %ld %u %lf", &c->k, &vr, &c->value) == 3) strcpy(c->kind, "at");
    else if (sscanf(line, "output %u", &vr) == 1) { outputs[recorded++] = vr; continue; }
    else if (sscanf(line, "step %lf %ld", &h, &steps) == 2) continue;
    else { fprintf(stderr, "bad plan line: %s", line); return 1; }
    c->vr = vr;
    commands++;
  }
  fclose(file);

  void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
  if (!lib) { fprintf(stderr, "%s: %s\n", argv[1], dlerror()); return 2; }
  LOAD(fmi2Instantiate) LOAD(fmi2FreeInstance) LOAD(fmi2SetupExperiment)
  LOAD(fmi2EnterInitializationMode) LOAD(fmi2ExitInitializationMode) LOAD(fmi2SetReal)
  LOAD(fmi2SetInteger) LOAD(fmi2GetReal) LOAD(fmi2DoStep) LOAD(fmi2Terminate)
  fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
  fmi2Component fmu = fmi2Instantiate("flight", fmi2CoSimulation, argv[2], "", &callbacks, fmi2False, fmi2False);
  if (!fmu) { fprintf(stderr, "instantiate failed\n"); return 4; }
  CHECK(fmi2SetupExperiment(fmu, fmi2False, 0, 0, fmi2True, h * (double)steps));
  for (int i = 0; i < commands; i++) {
    if (strcmp(plan[i].kind, "real") == 0) CHECK(fmi2SetReal(fmu, &plan[i].vr, 1, &plan[i].value));
    if (strcmp(plan[i].kind, "integer") == 0) {
      fmi2Integer n = (fmi2Integer)plan[i].value;
      CHECK(fmi2SetInteger(fmu, &plan[i].vr, 1, &n));
    }
  }
  CHECK(fmi2EnterInitializationMode(fmu));
  /* The inputs of time 0 in initialization mode, as fmpy sets them. */
  for (int i = 0; i < commands; i++)
    if (strcmp(plan[i].kind, "at") == 0 && plan[i].k == 0) CHECK(fmi2SetReal(fmu, &plan[i].vr, 1, &plan[i].value));
  CHECK(fmi2ExitInitializationMode(fmu));
  for (long k = 0;; k++) {
    double t = (double)k * h;
    CHECK(fmi2GetReal(fmu, outputs, (size_t)recorded, values));
    printf("%a", t);
    for (int i = 0; i < recorded; i++) printf(" %a", values[i]);
    putchar('\n');
    if (k == steps) break;
    for (int i = 0; i < commands; i++)
      if (strcmp(plan[i].kind, "at") == 0 && plan[i].k == k && k > 0) CHECK(fmi2SetReal(fmu, &plan[i].vr, 1, &plan[i].value));
    CHECK(fmi2DoStep(fmu, t, h, fmi2True));
  }
  CHECK(fmi2Terminate(fmu));
  fmi2FreeInstance(fmu);
  dlclose(lib);
  return 0;
}

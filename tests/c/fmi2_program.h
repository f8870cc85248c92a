/* What the small FMI 2.0 C programs of tests/c/ (harness.c, flight.c) share:
   a logger that prints every message to stderr as "[instance|status|category]
   message", LOAD (the function of that name looked up with dlsym into a local
   of its type; returns 2 from main if missing) and CHECK (returns 3 from
   main unless the call gives fmi2OK). */
#ifndef HEXACOPTER_TEST_FMI2_PROGRAM_H
#define HEXACOPTER_TEST_FMI2_PROGRAM_H

#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>

#include "fmi2Functions.h"

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
  (void)env;
  va_list args;
  va_start(args, message);
  fprintf(stderr, "[%s|%d|%s] ", name, status, category);
  vfprintf(stderr, message, args);
  fputc('\n', stderr);
  va_end(args);
}

#define LOAD(name)                                                       \
  name##TYPE *name = (name##TYPE *)dlsym(lib, #name);                    \
  if (!name) { fprintf(stderr, "missing %s\n", #name); return 2; }

#define CHECK(call)                                                      \
  do { fmi2Status s_ = (call);                                           \
       if (s_ != fmi2OK) { fprintf(stderr, "%s -> %d\n", #call, s_); return 3; } } while (0)

#endif

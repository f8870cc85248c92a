/* dlopen, dlsym, dlclose and dlerror over LoadLibrary and GetProcAddress, so
   that the C importers of tests/c/ build unchanged for Windows (MinGW-w64)
   and load the FMU's DLL as a Windows importer does. Test-only. */
#ifndef HEXACOPTER_TEST_DLFCN_H
#define HEXACOPTER_TEST_DLFCN_H

#include <stdio.h>
#include <windows.h>

#define RTLD_LAZY 1
#define RTLD_NOW 2
#define RTLD_LOCAL 0

static char dlfcn_error_[64];

static void *dlopen(const char *path, int mode) {
  (void)mode;
  HMODULE module = LoadLibraryA(path);
  if (!module) snprintf(dlfcn_error_, sizeof dlfcn_error_, "LoadLibrary failed: error %lu", GetLastError());
  return (void *)module;
}

static void *dlsym(void *module, const char *name) {
  /* The cast through an integer silences -Wcast-function-type: the caller
     casts the address to the function's real type. */
  return (void *)(INT_PTR)GetProcAddress((HMODULE)module, name);
}

static int dlclose(void *module) { return FreeLibrary((HMODULE)module) ? 0 : 1; }

static char *dlerror(void) { return dlfcn_error_; }

#endif

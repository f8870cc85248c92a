/* A test-only stand-in for Windows' bcryptprimitives.dll, which Wine 8.0
   lacks: Rust's standard library on Windows 10 and later imports ProcessPrng
   from it (for the seeds of its hash maps), so without it the FMU's DLL does
   not load under that Wine. This one fills the buffer from RtlGenRandom
   (advapi32's SystemFunction036), which Wine has. It is put beside the test
   programs only; the FMU's DLL is the one that ships, unchanged. */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
  while (length > 0) {
    ULONG chunk = length > 0x10000000 ? 0x10000000 : (ULONG)length;
    if (!SystemFunction036(data, chunk)) return FALSE;
    data += chunk;
    length -= chunk;
  }
  return TRUE; /* as Windows documents: ProcessPrng always succeeds */
}

/* A stand-in for Windows' bcryptprimitives.dll, for Wine 8.0 (Debian 12)
 * only, which lacks it: Rust's standard library (1.78 and later) takes its
 * random numbers from ProcessPrng there, so no Rust program starts under
 * that Wine without it. .ci/windows builds it into the Wine prefix the
 * tests run in; it is never shipped (Windows 10 and later have their own).
 * ProcessPrng is served by RtlGenRandom (advapi32's SystemFunction036). */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
  while (length > 0) {
    ULONG chunk = length > 0x7fffffff ? 0x7fffffff : (ULONG)length;
    if (!SystemFunction036(data, chunk)) {
      return FALSE;
    }
    data += chunk;
    length -= chunk;
  }
  return TRUE;
}

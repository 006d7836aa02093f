#include "semihost.h"

enum { SYS_WRITE0 = 0x04, SYS_EXIT = 0x18 };
enum { ADP_STOPPED_APPLICATION_EXIT = 0x20026, ADP_STOPPED_RUN_TIME_ERROR = 0x20023 };

static int semihost_call(int op, const void* arg) {
  register int r0 __asm__("r0") = op;
  register const void* r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

void rkse_semihost_puts(const char* s) { (void)semihost_call(SYS_WRITE0, s); }

void rkse_semihost_put_int(long long v) {
  char buf[24];
  int i = 23;
  unsigned long long u = v < 0 ? 0ull - (unsigned long long)v : (unsigned long long)v;
  buf[i] = '\0';
  do {
    buf[--i] = (char)('0' + (int)(u % 10u));
    u /= 10u;
  } while (u != 0u);
  if (v < 0) buf[--i] = '-';
  rkse_semihost_puts(buf + i);
}

void rkse_semihost_put_sci(double v) {
  char buf[24];
  int n = 0, e = 0, i;
  long digits;
  if (v != v) {
    rkse_semihost_puts("nan");
    return;
  }
  if (v < 0) {
    buf[n++] = '-';
    v = -v;
  }
  if (v > 1e300) {
    buf[n] = '\0';
    rkse_semihost_puts(buf);
    rkse_semihost_puts("inf");
    return;
  }
  if (v != 0) {
    while (v >= 10) { v /= 10; ++e; }
    while (v < 1) { v *= 10; --e; }
  }
  digits = (long)(v * 1e5 + 0.5); /* 6 significant digits */
  if (digits >= 1000000) { digits /= 10; ++e; }
  buf[n++] = (char)('0' + (int)(digits / 100000));
  buf[n++] = '.';
  for (i = 4; i >= 0; --i) {
    long p = 1;
    int k;
    for (k = 0; k < i; ++k) p *= 10;
    buf[n++] = (char)('0' + (int)((digits / p) % 10));
  }
  buf[n++] = 'e';
  if (e < 0) { buf[n++] = '-'; e = -e; } else { buf[n++] = '+'; }
  buf[n++] = (char)('0' + e / 10);
  buf[n++] = (char)('0' + e % 10);
  buf[n] = '\0';
  rkse_semihost_puts(buf);
}

void rkse_semihost_exit(int code) {
  /* AArch32 SYS_EXIT takes the reason code itself: ApplicationExit -> status 0, others -> 1. */
  (void)semihost_call(SYS_EXIT, (const void*)(code == 0 ? ADP_STOPPED_APPLICATION_EXIT : ADP_STOPPED_RUN_TIME_ERROR));
  for (;;) {
  }
}

/* Instruction budget on the target: calls the composed servo step (Exp A, N = 1) and the RKSE
 * step over recorded inputs between marker functions, and the same loops with an empty function
 * of the same signature. tests/target/count_insns.sh runs this image in QEMU one instruction per
 * translation block (-singlestep -d exec,nochain) and counts the instructions executed between
 * the markers: (servo loop - empty loop) / RKSE_BENCH_N is the cost of one rkse_f_servo_step
 * call, everything it calls included, less the empty function's own two instructions. */
#include "rkse/rkse.h"
#include "rkse_tv.h"
#include "rkse_tv_a.h"
#include "rkse_tv_rkse.h"
#include "semihost.h"

#define RKSE_BENCH_N 200

__attribute__((noipa)) void rkse_bench_begin(void) { __asm__ volatile("" ::: "memory"); }
__attribute__((noipa)) void rkse_bench_end(void) { __asm__ volatile("" ::: "memory"); }
__attribute__((noipa)) rkse_status_t rkse_bench_empty_servo(rkse_f_servo* s, int64_t count, float a, float r) {
  (void)s;
  (void)count;
  (void)a;
  (void)r;
  return 0;
}
__attribute__((noipa)) rkse_status_t rkse_bench_empty_estimator(rkse_f_estimator* e, int64_t count, float a) {
  (void)e;
  (void)count;
  (void)a;
  return 0;
}

static rkse_f_servo g_servo;
static rkse_f_estimator g_est;
volatile rkse_status_t g_sink;

int main(void) {
  rkse_status_t st = 0;
  int k;
  rkse_f_servo_configure(&g_servo, &rkse_tv_a_servo);
  rkse_f_estimator_configure(&g_est, &rkse_tv_rkse_servo.estimator, RKSE_RESET);
  /* Warm up past the first (initialising) sample so every measured step is a regular one. */
  st |= rkse_f_servo_step(&g_servo, rkse_tv_a_in[0].count, rkse_tv_a_in[0].a_m_mps2, rkse_tv_a_in[0].y_r_um);
  st |= rkse_f_estimator_step(&g_est, rkse_tv_rkse_in_[0].count, rkse_tv_rkse_in_[0].a_m_mps2);

  rkse_bench_begin(); /* window 1: servo */
  for (k = 1; k <= RKSE_BENCH_N; ++k) st |= rkse_f_servo_step(&g_servo, rkse_tv_a_in[k].count, rkse_tv_a_in[k].a_m_mps2, rkse_tv_a_in[k].y_r_um);
  rkse_bench_end();
  rkse_bench_begin(); /* window 2: empty function, same loop */
  for (k = 1; k <= RKSE_BENCH_N; ++k) st |= rkse_bench_empty_servo(&g_servo, rkse_tv_a_in[k].count, rkse_tv_a_in[k].a_m_mps2, rkse_tv_a_in[k].y_r_um);
  rkse_bench_end();
  rkse_bench_begin(); /* window 3: RKSE alone */
  for (k = 1; k <= RKSE_BENCH_N; ++k) st |= rkse_f_estimator_step(&g_est, rkse_tv_rkse_in_[k].count, rkse_tv_rkse_in_[k].a_m_mps2);
  rkse_bench_end();
  rkse_bench_begin(); /* window 4: empty function, same loop */
  for (k = 1; k <= RKSE_BENCH_N; ++k) st |= rkse_bench_empty_estimator(&g_est, rkse_tv_rkse_in_[k].count, rkse_tv_rkse_in_[k].a_m_mps2);
  rkse_bench_end();
  g_sink = st;
  rkse_semihost_puts("rkse bench: done, steps = ");
  rkse_semihost_put_int(RKSE_BENCH_N);
  rkse_semihost_puts("\n");
  return (st & RKSE_STATUS_ERROR_MASK) != 0u;
}

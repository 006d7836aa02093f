/* Instruction budget on the target: calls each step of the C API over recorded inputs between
 * marker functions, and the same loop with an empty function of the same signature: the composed
 * servo step (Exp A, N = 1), the RKSE step, and every other estimator alone at its nominal period
 * (rkse_tv_est.h). tests/target/count_insns.sh runs this image in QEMU one instruction per
 * translation block (-singlestep -d exec,nochain) and counts the instructions executed between
 * the markers: (step loop - empty loop) / RKSE_BENCH_N is the cost of one call, everything it calls
 * included, less the empty function's own two instructions. The image prints each pair's label
 * ("bench window 3: rkse_bias") for the script. */
#include "rkse/rkse.h"
#include "rkse_tv.h"
#include "rkse_tv_a.h"
#include "rkse_tv_rkse.h"
#include "rkse_tv_servo_diff.h"
#include "rkse_tv_servo_kkf.h"
#include "rkse_tv_servo_kkf_bias.h"
#include "rkse_tv_servo_pll.h"
#include "rkse_tv_servo_rkse_bias.h"
#include "rkse_tv_servo_rkse_ct.h"
#include "semihost.h"
#include "tv_estimators.h"

#define RKSE_BENCH_N 200 /* rkse_tv_est.h's log is at the nominal period up to sample 399 */

__attribute__((noipa)) void rkse_bench_begin(void) { __asm__ volatile("" ::: "memory"); }
__attribute__((noipa)) void rkse_bench_end(void) { __asm__ volatile("" ::: "memory"); }
__attribute__((noipa)) rkse_status_t rkse_bench_empty_servo(rkse_f_servo* s, int64_t count, float a, float r) {
  (void)s;
  (void)count;
  (void)a;
  (void)r;
  return 0;
}
__attribute__((noipa)) rkse_status_t rkse_bench_empty_step(void* e, int64_t count, float a) {
  (void)e;
  (void)count;
  (void)a;
  return 0;
}
__attribute__((noipa)) rkse_status_t rkse_bench_empty_edge(void* e, int64_t count, float a, float age) {
  (void)e;
  (void)count;
  (void)a;
  (void)age;
  return 0;
}

static rkse_f_servo g_servo;
static rkse_f_estimator g_est;
volatile rkse_status_t g_sink;
static int g_windows = 0;

static void print_label(const char* name) {
  rkse_semihost_puts("bench window ");
  rkse_semihost_put_int(++g_windows);
  rkse_semihost_puts(": ");
  rkse_semihost_puts(name);
  rkse_semihost_puts("\n");
}

/* The pair of windows of one estimator alone (tv_estimators.h) over the inputs of rkse_tv_est.h:
 * its step on samples 1..N (sample 0 initialises first), then the empty function of the same
 * arguments. */
#define TV_EMPTY_plain(e, in) rkse_bench_empty_step(e, (in)->count, (in)->a_m_mps2)
#define TV_EMPTY_edge(e, in) rkse_bench_empty_edge(e, (in)->count, (in)->a_m_mps2, (in)->edge_age_s)
#define BENCH_PAIR(name, obj, MODE, kind, label)                                                    \
  static rkse_status_t bench_##name(void) {                                                         \
    static rkse_f_##obj e;                                                                          \
    rkse_status_t st = TV_CONFIGURE(name, obj, MODE, &e);                                           \
    int k;                                                                                          \
    st |= TV_STEP(obj, kind, &e, &rkse_tv_est_in_[0]);                                              \
    rkse_bench_begin();                                                                             \
    for (k = 1; k <= RKSE_BENCH_N; ++k) st |= TV_STEP(obj, kind, &e, &rkse_tv_est_in_[k]);          \
    rkse_bench_end();                                                                               \
    rkse_bench_begin();                                                                             \
    for (k = 1; k <= RKSE_BENCH_N; ++k) st |= TV_EMPTY_##kind(&e, &rkse_tv_est_in_[k]);             \
    rkse_bench_end();                                                                               \
    print_label(label);                                                                             \
    return st;                                                                                      \
  }
TV_ESTIMATORS(BENCH_PAIR)
#define BENCH_CALL(name, obj, MODE, kind, label) st |= bench_##name();

/* The servo of rkse_tv_a.h with another estimator (rkse_tv_servo_<name>.h, designed for T_s): its
 * coefficients composed from rkse_tv_a_servo's parts, then the servo step over rkse_tv_a's inputs. */
#define BENCH_SERVO(name, obj, coeffs, label)                                                              \
  static rkse_status_t bench_servo_##name(void) {                                                         \
    static rkse_f_servo_##coeffs c;                                                                        \
    static rkse_f_servo_##obj s;                                                                           \
    rkse_status_t st;                                                                                      \
    int k;                                                                                                 \
    c.dob = rkse_tv_a_servo.dob;                                                                           \
    c.accel_dob = rkse_tv_a_servo.accel_dob;                                                               \
    c.position_dob = rkse_tv_a_servo.position_dob;                                                         \
    c.estimator = rkse_tv_servo_##name##_##obj;                                                            \
    c.reset_mode = rkse_tv_a_servo.reset_mode;                                                             \
    c.estimator_input = rkse_tv_a_servo.estimator_input;                                                   \
    c.imp = rkse_tv_a_servo.imp;                                                                           \
    c.step_s = rkse_tv_a_servo.step_s;                                                                     \
    c.estimator_ratio = rkse_tv_a_servo.estimator_ratio;                                                   \
    c.encoder_offset_um = rkse_tv_a_servo.encoder_offset_um;                                               \
    st = rkse_f_servo_##obj##_configure(&s, &c);                                                           \
    st |= rkse_f_servo_##obj##_step(&s, rkse_tv_a_in[0].count, rkse_tv_a_in[0].a_m_mps2, rkse_tv_a_in[0].y_r_um); \
    rkse_bench_begin();                                                                                    \
    for (k = 1; k <= RKSE_BENCH_N; ++k)                                                                    \
      st |= rkse_f_servo_##obj##_step(&s, rkse_tv_a_in[k].count, rkse_tv_a_in[k].a_m_mps2, rkse_tv_a_in[k].y_r_um); \
    rkse_bench_end();                                                                                      \
    rkse_bench_begin();                                                                                    \
    for (k = 1; k <= RKSE_BENCH_N; ++k)                                                                    \
      st |= rkse_bench_empty_servo((rkse_f_servo*)0, rkse_tv_a_in[k].count, rkse_tv_a_in[k].a_m_mps2, rkse_tv_a_in[k].y_r_um); \
    rkse_bench_end();                                                                                      \
    print_label(label);                                                                                    \
    return st;                                                                                             \
  }
BENCH_SERVO(rkse_ct, crossing, crossing_coeffs, "rkse_f_servo_crossing_step (Exp A, N = 1, rkse_ct)")
BENCH_SERVO(rkse_bias, bias, bias_coeffs, "rkse_f_servo_bias_step (Exp A, N = 1, rkse_bias)")
BENCH_SERVO(kkf, kkf, kalman_coeffs, "rkse_f_servo_kkf_step (Exp A, N = 1, kkf)")
BENCH_SERVO(kkf_bias, kkf_bias, kalman_coeffs, "rkse_f_servo_kkf_bias_step (Exp A, N = 1, kkf with its bias state)")
BENCH_SERVO(pll, pll, pll_coeffs, "rkse_f_servo_pll_step (Exp A, N = 1, pll)")
BENCH_SERVO(diff, diff, diff_coeffs, "rkse_f_servo_diff_step (Exp A, N = 1, diff)")

int main(void) {
  rkse_status_t st = 0;
  int k;
  rkse_f_servo_configure(&g_servo, &rkse_tv_a_servo);
  rkse_f_estimator_configure(&g_est, &rkse_tv_rkse_servo.estimator, RKSE_RESET);
  /* Warm up past the first (initialising) sample so every measured step is a regular one. */
  st |= rkse_f_servo_step(&g_servo, rkse_tv_a_in[0].count, rkse_tv_a_in[0].a_m_mps2, rkse_tv_a_in[0].y_r_um);
  st |= rkse_f_estimator_step(&g_est, rkse_tv_rkse_in_[0].count, rkse_tv_rkse_in_[0].a_m_mps2);

  rkse_bench_begin(); /* pair 1: servo */
  for (k = 1; k <= RKSE_BENCH_N; ++k) st |= rkse_f_servo_step(&g_servo, rkse_tv_a_in[k].count, rkse_tv_a_in[k].a_m_mps2, rkse_tv_a_in[k].y_r_um);
  rkse_bench_end();
  rkse_bench_begin();
  for (k = 1; k <= RKSE_BENCH_N; ++k) st |= rkse_bench_empty_servo(&g_servo, rkse_tv_a_in[k].count, rkse_tv_a_in[k].a_m_mps2, rkse_tv_a_in[k].y_r_um);
  rkse_bench_end();
  print_label("rkse_f_servo_step (Exp A, N = 1)");
  rkse_bench_begin(); /* pair 2: RKSE alone, the vectors of rkse_tv.h */
  for (k = 1; k <= RKSE_BENCH_N; ++k) st |= rkse_f_estimator_step(&g_est, rkse_tv_rkse_in_[k].count, rkse_tv_rkse_in_[k].a_m_mps2);
  rkse_bench_end();
  rkse_bench_begin();
  for (k = 1; k <= RKSE_BENCH_N; ++k) st |= rkse_bench_empty_step(&g_est, rkse_tv_rkse_in_[k].count, rkse_tv_rkse_in_[k].a_m_mps2);
  rkse_bench_end();
  print_label("rkse_f_estimator_step (RKSE, current form; the RKSE vectors of rkse_tv.h)");

  TV_ESTIMATORS(BENCH_CALL)
  st |= bench_servo_rkse_ct();
  st |= bench_servo_rkse_bias();
  st |= bench_servo_kkf();
  st |= bench_servo_kkf_bias();
  st |= bench_servo_pll();
  st |= bench_servo_diff();
  g_sink = st;
  rkse_semihost_puts("rkse bench: done, steps = ");
  rkse_semihost_put_int(RKSE_BENCH_N);
  rkse_semihost_puts("\n");
  return (st & RKSE_STATUS_ERROR_MASK) != 0u;
}

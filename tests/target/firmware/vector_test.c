/* On-target test: replays the recorded inputs (tests/target/gen_vectors) through the float C API
 * on the Cortex-M4F -- the composed servo of Exp A and Exp B and the RKSE alone -- and reports
 * over semihosting the largest difference from the host's double results. Passes (exit 0) when
 * every difference is inside the bounds of rkse_tv.h (docs/target.md):
 *   |u_c - u_c,host| <= RKSE_TV_BOUND_UC_V, |y_hat - y_hat,host| <= RKSE_TV_BOUND_Y_*_UM, same for v;
 *   |u_d - u_d,host| <= G sum_{j<k} |u_c(j) - u_c,host(j)| + RKSE_TV_BOUND_UD_ROUND_V, because the
 *   replay has no plant in the loop and the DOB integrates the controller's differences (gain G);
 * no status error flag after the first sample, and every output finite. Then every other estimator
 * of the C API alone (rkse_tv_est.h, coefficients from rkse::io::emit_c_estimator_header) on a log
 * with a NaN a_m, late samples, a gap, a refused period and edge times: within float-precision
 * bounds of the host's double run, every status equal to the host's float run, every output finite. */
#include <math.h>

#include "rkse/rkse.h"
#include "rkse_tv.h"
#include "rkse_tv_a.h"
#include "rkse_tv_b.h"
#include "rkse_tv_rkse.h"
#include "semihost.h"
#include "tv_estimators.h"

static int g_failed = 0;

static void report(const char* what, double value, double bound) {
  const int ok = value <= bound && value == value;
  rkse_semihost_puts(ok ? "  ok   " : "  FAIL ");
  rkse_semihost_puts(what);
  rkse_semihost_puts(" = ");
  rkse_semihost_put_sci(value);
  rkse_semihost_puts(" (bound ");
  rkse_semihost_put_sci(bound);
  rkse_semihost_puts(")\n");
  if (!ok) g_failed = 1;
}

static double dmax(double a, double b) { return a > b ? a : b; }

static rkse_f_servo g_servo; /* caller memory: .bss */

static void servo_case(const char* name, const rkse_f_servo_coeffs* c, const rkse_tv_servo_in* in,
                       const rkse_tv_out* out, double gain) {
  double duc = 0, dud_excess = 0, dy = 0, dv = 0, sum_duc = 0;
  long errors = 0, nonfinite = 0;
  int k;
  rkse_semihost_puts(name);
  rkse_semihost_puts("\n");
  if (rkse_f_servo_configure(&g_servo, c) != RKSE_STATUS_OK) {
    rkse_semihost_puts("  FAIL configure\n");
    g_failed = 1;
    return;
  }
  for (k = 0; k < RKSE_TV_SERVO_N; ++k) {
    rkse_f_estimate x;
    const rkse_status_t st = rkse_f_servo_step(&g_servo, in[k].count, in[k].a_m_mps2, in[k].y_r_um);
    const float uc = rkse_f_servo_u_c(&g_servo), ud = rkse_f_servo_u_d(&g_servo);
    double e;
    rkse_f_servo_estimate(&g_servo, &x);
    if ((st & RKSE_STATUS_ERROR_MASK) != 0u) ++errors;
    if (!isfinite(uc) || !isfinite(ud) || !isfinite(rkse_f_servo_u(&g_servo)) || !isfinite(x.y_um) || !isfinite(x.v_mps)) ++nonfinite;
    e = fabs((double)ud - out[k].u_d_v) - gain * sum_duc;
    dud_excess = dmax(dud_excess, e);
    e = fabs((double)uc - out[k].u_c_v);
    sum_duc += e;
    duc = dmax(duc, e);
    dy = dmax(dy, fabs(x.y_um - out[k].y_hat_um));
    dv = dmax(dv, fabs((double)x.v_mps - out[k].v_hat_mps));
  }
  report("max |u_c - host| [V]", duc, RKSE_TV_BOUND_UC_V);
  report("max |u_d - host| - G sum|du_c| [V]", dud_excess, RKSE_TV_BOUND_UD_ROUND_V);
  report("max |y_hat - host| [um]", dy, RKSE_TV_BOUND_Y_SERVO_UM);
  report("max |v_hat - host| [m/s]", dv, RKSE_TV_BOUND_V_SERVO_MPS);
  report("samples with an error status", (double)errors, 0);
  report("non-finite outputs", (double)nonfinite, 0);
}

static void rkse_case(void) {
  static rkse_f_estimator e;
  double dy = 0, dv = 0;
  long errors = 0, resets = 0;
  int k;
  rkse_semihost_puts("RKSE alone (h = 50 us, 1.2 m from the origin)\n");
  if (rkse_f_estimator_configure(&e, &rkse_tv_rkse_servo.estimator, RKSE_RESET) != RKSE_STATUS_OK) {
    rkse_semihost_puts("  FAIL configure\n");
    g_failed = 1;
    return;
  }
  for (k = 0; k < RKSE_TV_RKSE_N; ++k) {
    rkse_f_estimate x;
    const rkse_status_t st = rkse_f_estimator_step(&e, rkse_tv_rkse_in_[k].count, rkse_tv_rkse_in_[k].a_m_mps2);
    rkse_f_estimator_get(&e, &x);
    if ((st & RKSE_STATUS_ERROR_MASK) != 0u || !isfinite(x.y_offset_um) || !isfinite(x.v_mps)) ++errors;
    if ((st & RKSE_STATUS_TRANSITION_RESET) != 0u) ++resets;
    dy = dmax(dy, fabs(x.y_um - rkse_tv_rkse_out[k].y_hat_um));
    dv = dmax(dv, fabs((double)x.v_mps - rkse_tv_rkse_out[k].v_hat_mps));
  }
  report("max |y_hat - host| [um]", dy, RKSE_TV_BOUND_Y_RKSE_UM);
  report("max |v_hat - host| [m/s]", dv, RKSE_TV_BOUND_V_RKSE_MPS);
  report("samples with an error status or non-finite output", (double)errors, 0);
  rkse_semihost_puts("  transition resets: ");
  rkse_semihost_put_int(resets);
  rkse_semihost_puts("\n");
  if (resets < 100) {
    rkse_semihost_puts("  FAIL too few resets: the vectors do not exercise the RKSE\n");
    g_failed = 1;
  }
}

/* One estimator alone over the log of rkse_tv_est.h (tv_estimators.h: its vectors `name`, its C
 * object `obj`, reset mode, kind of steps): the emitted coefficients installed, every sample
 * stepped at the nominal period or after its h. */
#define TV_EST_CASE(name, obj, MODE, kind, label)                                                   \
  static void est_case_##name(void) {                                                               \
    static rkse_f_##obj e; /* caller memory: .bss */                                                \
    double dy = 0, dv = 0;                                                                          \
    long status_diff = 0, nonfinite = 0;                                                            \
    int k;                                                                                          \
    rkse_semihost_puts(#name " alone (8 kHz, 3 m from the origin, NaN, gap, refused period)\n");    \
    if (TV_CONFIGURE(name, obj, MODE, &e) != RKSE_STATUS_OK) {                                      \
      rkse_semihost_puts("  FAIL configure\n");                                                     \
      g_failed = 1;                                                                                 \
      return;                                                                                       \
    }                                                                                               \
    for (k = 0; k < RKSE_TV_EST_N; ++k) {                                                           \
      const rkse_tv_est_in* in = &rkse_tv_est_in_[k];                                               \
      const rkse_tv_est_out* out = &rkse_tv_est_##name##_out[k];                                    \
      rkse_f_estimate x;                                                                            \
      const rkse_status_t st = in->h_s == rkse_tv_est_##name##_##obj.step_s ? TV_STEP(obj, kind, &e, in) \
                                                                             : TV_STEP_H(obj, kind, &e, in); \
      rkse_f_##obj##_get(&e, &x);                                                                   \
      if (st != out->status_float) ++status_diff;                                                   \
      if (!isfinite(x.y_um) || !isfinite(x.v_mps) || !isfinite(x.y_offset_um)) ++nonfinite;         \
      dy = dmax(dy, fabs(x.y_um - out->y_hat_um));                                                  \
      dv = dmax(dv, fabs((double)x.v_mps - out->v_hat_mps));                                        \
    }                                                                                               \
    report("max |y_hat - host| [um]", dy, rkse_tv_est_##name##_bound[0]);                           \
    report("max |v_hat - host| [m/s]", dv, rkse_tv_est_##name##_bound[1]);                          \
    report("samples whose status differs from the host's float run", (double)status_diff, 0);       \
    report("non-finite outputs", (double)nonfinite, 0);                                             \
  }
TV_ESTIMATORS(TV_EST_CASE)
#define TV_EST_CALL(name, obj, MODE, kind, label) est_case_##name();

int main(void) {
  rkse_semihost_puts("rkse target vectors: Cortex-M4F, float C API vs host double\n");
  servo_case("servo Exp A (accel DOB + RKSE + IMP, T_s = 0.2 ms)", &rkse_tv_a_servo, rkse_tv_a_in, rkse_tv_a_out,
             RKSE_TV_A_DOB_GAIN);
  servo_case("servo Exp B (position DOB + SSE on u_c + IMP)", &rkse_tv_b_servo, rkse_tv_b_in, rkse_tv_b_out,
             RKSE_TV_B_DOB_GAIN);
  rkse_case();
  TV_ESTIMATORS(TV_EST_CALL)
  rkse_semihost_puts(g_failed ? "RKSE TARGET FAIL\n" : "RKSE TARGET PASS\n");
  return g_failed;
}

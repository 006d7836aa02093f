/* The main loop of a drive running the servo of Zheng & Fu (2009), Fig. 6, through the C API:
 * every T_s read the encoder counter and the accelerometer's ADC, unwrap the 16-bit counter into
 * the 64-bit count, step the composed servo (Exp A: acceleration DOB + RKSE + IMP), write the DAC.
 *
 * The coefficients come from the host, no design math on the target:
 *   rkse design --emit-c rkse_design.h --float --step-s 2e-4 --bandwidth-hz 40 --resolution-um 10
 * (T_s = 0.2 ms, estimator at T_s as on the paper's DSP. With --estimator-ratio N > 1 the
 * estimator runs N times faster: call rkse_f_servo_estimator_step on the N - 1 estimator ticks
 * between two controller ticks; see docs/target.md).
 *
 * Built for the Cortex-M4F by tests/target (ctest -L target), where drive_hal.h is implemented by
 * a simulated stage under QEMU (target/hal_qemu.c). */
#include <math.h>
#include <stdint.h>

#include "drive_hal.h"
#include "rkse/rkse.h"
#include "rkse_design.h"

/* Reference: a 10 Hz sine of 500 um, the frequency w0 the IMP controller's internal model rejects. */
#define REF_AMPLITUDE_UM 500.0f
#define REF_SAMPLES_PER_PERIOD 500u /* 10 Hz at T_s = 0.2 ms */

static rkse_f_servo servo; /* the servo lives in caller memory (.bss): no heap */

static float reference_um(uint32_t k) {
  const float phase = (float)(k % REF_SAMPLES_PER_PERIOD) * (6.28318531f / (float)REF_SAMPLES_PER_PERIOD);
  return REF_AMPLITUDE_UM * sinf(phase);
}

static uint16_t volts_to_dac(float u_v) {
  /* The servo already limits |u| to u_limit_v <= full scale; clamp the code anyway. */
  float code = (u_v / DRIVE_DAC_FULL_SCALE_V + 1.0f) * (0.5f * (float)DRIVE_DAC_CODES);
  if (code < 0.0f) code = 0.0f;
  if (code > (float)(DRIVE_DAC_CODES - 1)) code = (float)(DRIVE_DAC_CODES - 1);
  return (uint16_t)(code + 0.5f);
}

int main(void) {
  int64_t count;
  uint32_t k = 0;
  if (rkse_f_servo_configure(&servo, &rkse_design_servo) != RKSE_STATUS_OK) {
    hal_report_status(RKSE_STATUS_INVALID_CONFIG); /* wrong header for this build: do not run */
    return 1;
  }
  /* The power-up reading is taken as a signed 16-bit count: the origin is where the counter read 0.
   * From then on the count is 64-bit and never wraps. */
  count = rkse_unwrap_counter16(0, hal_encoder_counter());
  while (hal_wait_for_tick()) {
    /* 1. Sample both sensors at the tick. */
    const uint16_t raw = hal_encoder_counter();
    const int16_t adc = hal_adc_accel();
    /* 2. Unwrap: exact as long as the stage moves less than 2^15 counts per T_s (32768 x 10 um
     *    in 0.2 ms = 1.6 km/s here); a 32-bit counter uses rkse_unwrap_counter32. */
    count = rkse_unwrap_counter16(count, raw);
    {
      const float a_m_mps2 = (float)adc * DRIVE_ACCEL_MPS2_PER_COUNT;
      const float y_r_um = reference_um(k++);
      /* 3. One composed step: estimator (resets of the count), DOB, IMP, limit. */
      const rkse_status_t st = rkse_f_servo_step(&servo, count, a_m_mps2, y_r_um);
      const float u_v = rkse_f_servo_u(&servo); /* never NaN; |u| <= u_limit_v */
      /* 4. Output at once: u(k) is held over [t_k, t_k+1). */
      hal_dac_write(volts_to_dac(u_v));
      if ((st & RKSE_STATUS_ERROR_MASK) != 0u) hal_report_status(st);
      hal_trace(y_r_um, u_v);
    }
  }
  return hal_finish();
}

/* drive_hal.h on QEMU: a simulated stage behind the registers. Nominal plant of Table II
 * (k_f = 50 N/V, M = 3.31 kg) with 1.5 N Coulomb friction, exact ZOH of the DAC voltage over
 * T_s = 0.2 ms, a 10 um encoder whose 16-bit counter starts at 65530 (so it wraps in both
 * directions every period), an accelerometer with bias and a 16-bit ADC, a 12-bit DAC.
 * hal_finish() checks the loop tracked the reference and that the counter wrapped. */
#include <math.h>

#include "drive_hal.h"
#include "semihost.h"

#define SIM_TICKS 4000 /* 0.8 s */
#define SIM_STEP_S 2e-4
#define SIM_RESOLUTION_UM 10.0

static double y_um = -57.0; /* quantises to count -6: the counter reads 65530 */
static double v_mps = 0, a_mps2 = 0, u_v = 0;
static long tick = 0, wraps_up = 0, wraps_down = 0, faults = 0;
static uint16_t last_raw = 65530u;
static double err_max = 0, err_sq = 0, u_max = 0;
static long err_n = 0;

uint16_t hal_encoder_counter(void) {
  const long count = (long)floor(y_um / SIM_RESOLUTION_UM + 0.5); /* eq. (3) */
  const uint16_t raw = (uint16_t)(unsigned long)count;
  if (raw < 1000u && last_raw > 64535u) ++wraps_up;
  if (raw > 64535u && last_raw < 1000u) ++wraps_down;
  last_raw = raw;
  return raw;
}

int16_t hal_adc_accel(void) {
  const double counts = (a_mps2 + 0.02) / (50.0 / 32768.0);
  const double c = counts > 32767.0 ? 32767.0 : counts < -32768.0 ? -32768.0 : counts;
  return (int16_t)(long)floor(c + 0.5);
}

void hal_dac_write(uint16_t code) { u_v = ((double)code - 2048.0) * (10.0 / 2048.0); }

int hal_wait_for_tick(void) {
  /* The stage moves over one T_s with the voltage written at the previous tick. */
  if (tick > 0) {
    const double friction = v_mps > 0 ? 1.5 : v_mps < 0 ? -1.5 : 0.0;
    a_mps2 = (50.0 * u_v - friction) / 3.31;
    y_um += 1e6 * (v_mps * SIM_STEP_S + 0.5 * a_mps2 * SIM_STEP_S * SIM_STEP_S);
    v_mps += a_mps2 * SIM_STEP_S;
  }
  return tick++ < SIM_TICKS;
}

void hal_report_status(uint32_t status) {
  (void)status;
  ++faults;
}

void hal_trace(float y_r_um, float u) {
  if (tick > SIM_TICKS / 2) { /* tracking error at t_k, after the transient */
    const double e = fabs(y_um - (double)y_r_um);
    err_max = e > err_max ? e : err_max;
    err_sq += e * e;
    ++err_n;
  }
  u_max = fabs((double)u) > u_max ? fabs((double)u) : u_max;
}

int hal_finish(void) {
  const double rms = err_n > 0 ? sqrt(err_sq / (double)err_n) : 0;
  const int ok = err_n > 0 && err_max < 20.0 && wraps_up >= 2 && wraps_down >= 2 && faults == 0;
  rkse_semihost_puts("example drive loop on QEMU: 16-bit counter wraps up ");
  rkse_semihost_put_int(wraps_up);
  rkse_semihost_puts(", down ");
  rkse_semihost_put_int(wraps_down);
  rkse_semihost_puts("\n  tracking error after 0.4 s: max ");
  rkse_semihost_put_sci(err_max);
  rkse_semihost_puts(" um, rms ");
  rkse_semihost_put_sci(rms);
  rkse_semihost_puts(" um (limit 20 um = 2 Delta); max |u| ");
  rkse_semihost_put_sci(u_max);
  rkse_semihost_puts(" V; error statuses ");
  rkse_semihost_put_int(faults);
  rkse_semihost_puts(ok ? "\nRKSE EXAMPLE PASS\n" : "\nRKSE EXAMPLE FAIL\n");
  return ok ? 0 : 1;
}

/* The board interface the example drive loop (main.c) needs. A real drive implements these with
 * its timer in encoder mode, its ADC, its DAC or PWM and a periodic timer interrupt; the QEMU
 * build implements them with a simulated stage (target/hal_qemu.c). */
#ifndef RKSE_DRIVE_HAL_H
#define RKSE_DRIVE_HAL_H
#include <stdint.h>

/* Accelerometer through a signed 16-bit ADC: +-32768 counts = +-50 m/s^2. */
#define DRIVE_ACCEL_MPS2_PER_COUNT (50.0f / 32768.0f)
/* 12-bit DAC to the amplifier: code 0..4095 = -10..+10 V (2048 = 0 V). */
#define DRIVE_DAC_CODES 4096
#define DRIVE_DAC_FULL_SCALE_V 10.0f

/** The 16-bit quadrature counter register (e.g. TIMx->CNT in encoder mode): wraps at 2^16. */
uint16_t hal_encoder_counter(void);
/** The accelerometer's ADC sample of the interval that ends at this tick. */
int16_t hal_adc_accel(void);
/** Drive voltage to the amplifier, held until the next write. */
void hal_dac_write(uint16_t code);
/** Waits for the next controller tick (T_s). Returns 0 when the run should end (simulation only;
 * firmware loops forever). */
int hal_wait_for_tick(void);
/** Called with a status that has an error flag (RKSE_STATUS_ERROR_MASK): log, count, trip. */
void hal_report_status(uint32_t status);
/** Optional trace of the reference and the output, e.g. to a debug buffer. */
void hal_trace(float y_r_um, float u_v);
/** End of a simulated run: 0 if the run met its checks. */
int hal_finish(void);

#endif

/* Arm semihosting (bkpt 0xAB): text output to the debugger's (here QEMU's) stdout and exit with
 * a status, for test images. A drive's production image does not link this. */
#ifndef RKSE_SEMIHOST_H
#define RKSE_SEMIHOST_H
void rkse_semihost_puts(const char* s);
/** Prints v with 6 significant digits in scientific notation ("-1.23457e-05"). */
void rkse_semihost_put_sci(double v);
void rkse_semihost_put_int(long long v);
/** Ends the run: QEMU exits with status 0 for code 0, 1 otherwise. */
void rkse_semihost_exit(int code) __attribute__((noreturn));
#endif

/* A C99 program on the installed C API (include/rkse/rkse.h) with coefficients from the installed
 * `rkse design --emit-c rkse_design.h`. Built by tests/consumer/run.cmake with CMake
 * (find_package, rkse::c and rkse::c_shared) and with gcc + pkg-config rkse-c. Exits non-zero
 * when the RKSE's transition reset does not land on the boundary crossed (eq. 21) or a call
 * on an unconfigured object is not refused. */
#include <stdio.h>
#include <string.h>

#include "rkse/rkse.h"
#include "rkse/version.h"
#include "rkse_design.h"

int main(void) {
  rkse_d_estimator e;
  rkse_d_estimate est;
  rkse_status_t st;
  memset(&e, 0, sizeof e);
  if (rkse_d_estimator_step(&e, 1, 0.0) != RKSE_STATUS_INVALID_CONFIG) return 1;
  st = rkse_d_estimator_configure(&e, &rkse_design_servo.estimator, RKSE_RESET);
  st |= rkse_d_estimator_init(&e, 0, 0.0, 0.0, 0.0);
  if (st != RKSE_STATUS_OK) return 2;
  st = rkse_d_estimator_step(&e, 1, 0.0); /* one cell up */
  rkse_d_estimator_get(&e, &est);
  if (!(st & RKSE_STATUS_TRANSITION_RESET) || est.count != 1 || est.y_um != 0.5 * RKSE_DESIGN_RESOLUTION_UM) return 3;
#ifdef RKSE_PACKAGE_VERSION
  if (strcmp(RKSE_PACKAGE_VERSION, RKSE_VERSION_STRING) != 0) return 4;
#endif
  printf("rkse %s: C consumer ok, y = %.3f um\n", RKSE_VERSION_STRING, est.y_um);
  return 0;
}

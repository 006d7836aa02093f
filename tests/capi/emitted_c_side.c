/* Compiled as C99 (-std=c99 -pedantic): the headers of `rkse design --emit-c --estimator` included
 * as firmware includes them. */
#include "emitted_c_side.h"

#include "rkse_ctest_est_rkse_d.h"
#include "rkse_ctest_est_rkse_f.h"
#include "rkse_ctest_est_rkse_paper_d.h"
#include "rkse_ctest_est_rkse_paper_f.h"
#include "rkse_ctest_est_sse_paper_d.h"
#include "rkse_ctest_est_sse_paper_f.h"
#include "rkse_ctest_est_rkse_edge_d.h"
#include "rkse_ctest_est_rkse_edge_f.h"
#include "rkse_ctest_est_rkse_guard_d.h"
#include "rkse_ctest_est_rkse_guard_f.h"
#include "rkse_ctest_est_rkse_ct_d.h"
#include "rkse_ctest_est_rkse_ct_f.h"
#include "rkse_ctest_est_rkse_ct_edge_d.h"
#include "rkse_ctest_est_rkse_ct_edge_f.h"
#include "rkse_ctest_est_rkse_bias_d.h"
#include "rkse_ctest_est_rkse_bias_f.h"
#include "rkse_ctest_est_kkf_d.h"
#include "rkse_ctest_est_kkf_f.h"
#include "rkse_ctest_est_kkf_tv_d.h"
#include "rkse_ctest_est_kkf_tv_f.h"
#include "rkse_ctest_est_kkf_bias_d.h"
#include "rkse_ctest_est_kkf_bias_f.h"
#include "rkse_ctest_est_pll_d.h"
#include "rkse_ctest_est_pll_f.h"
#include "rkse_ctest_est_diff_d.h"
#include "rkse_ctest_est_diff_f.h"

#define CTEST_EMITTED_DEF(name, obj, coeffs)                                                       \
  const rkse_f_##coeffs* ctest_emitted_##name##_f(void) { return &rkse_ctest_est_##name##_f_##obj; } \
  const rkse_d_##coeffs* ctest_emitted_##name##_d(void) { return &rkse_ctest_est_##name##_d_##obj; }
CTEST_EMITTED(CTEST_EMITTED_DEF)

void ctest_emitted_modes(uint8_t modes[10]) {
  modes[0] = RKSE_CTEST_EST_RKSE_F_RESET_MODE;
  modes[5] = RKSE_CTEST_EST_RKSE_D_RESET_MODE;
  modes[1] = RKSE_CTEST_EST_RKSE_PAPER_F_RESET_MODE;
  modes[6] = RKSE_CTEST_EST_RKSE_PAPER_D_RESET_MODE;
  modes[2] = RKSE_CTEST_EST_SSE_PAPER_F_RESET_MODE;
  modes[7] = RKSE_CTEST_EST_SSE_PAPER_D_RESET_MODE;
  modes[3] = RKSE_CTEST_EST_RKSE_EDGE_F_RESET_MODE;
  modes[8] = RKSE_CTEST_EST_RKSE_EDGE_D_RESET_MODE;
  modes[4] = RKSE_CTEST_EST_RKSE_GUARD_F_RESET_MODE;
  modes[9] = RKSE_CTEST_EST_RKSE_GUARD_D_RESET_MODE;
}

const rkse_f_guard_config* ctest_emitted_guard_f(void) { return &rkse_ctest_est_rkse_guard_f_guard; }
const rkse_d_guard_config* ctest_emitted_guard_d(void) { return &rkse_ctest_est_rkse_guard_d_guard; }

/* The estimators alone of rkse_tv_est.h (tests/target/gen_vectors.cpp, estimator_cases()), for
 * vector_test.c and bench.c: TV_ESTIMATORS(X) expands X(name, obj, MODE, kind, label) for each --
 * the vectors' name (rkse_tv_est_<name>_*), the C API object (rkse_f_<obj>), the reset mode of
 * rkse_f_estimator_configure (0 for the others), its steps (plain: *_step, *_step_h; edge:
 * *_step_edge, *_step_edge_h) and a label. */
#ifndef RKSE_TV_ESTIMATORS_H
#define RKSE_TV_ESTIMATORS_H
#include "rkse/rkse.h"
#include "rkse_tv_est.h"
#include "rkse_tv_est_diff.h"
#include "rkse_tv_est_kkf.h"
#include "rkse_tv_est_kkf_bias.h"
#include "rkse_tv_est_kkf_bias_tv.h"
#include "rkse_tv_est_kkf_tv.h"
#include "rkse_tv_est_pll.h"
#include "rkse_tv_est_rkse.h"
#include "rkse_tv_est_rkse_bias.h"
#include "rkse_tv_est_rkse_ct.h"
#include "rkse_tv_est_rkse_ct_edge.h"
#include "rkse_tv_est_rkse_edge.h"
#include "rkse_tv_est_rkse_paper.h"
#include "rkse_tv_est_sse.h"

#define TV_ESTIMATORS(X)                                                                                  \
  X(sse, estimator, RKSE_TV_EST_SSE_RESET_MODE, plain, "rkse_f_estimator_step (SSE, current form)")         \
  X(rkse, estimator, RKSE_TV_EST_RKSE_RESET_MODE, plain, "rkse_f_estimator_step (RKSE, current form)")      \
  X(rkse_paper, estimator, RKSE_TV_EST_RKSE_PAPER_RESET_MODE, plain, "rkse_f_estimator_step (RKSE, paper form)") \
  X(rkse_edge, estimator, RKSE_TV_EST_RKSE_EDGE_RESET_MODE, edge, "rkse_f_estimator_step_edge (rkse_edge)")  \
  X(rkse_ct, crossing, 0, plain, "rkse_f_crossing_step (rkse_ct)")                                          \
  X(rkse_ct_edge, crossing, 0, edge, "rkse_f_crossing_step_edge (rkse_ct_edge)")                            \
  X(rkse_bias, bias, 0, plain, "rkse_f_bias_step (rkse_bias)")                                              \
  X(kkf, kkf, 0, plain, "rkse_f_kkf_step (kkf, steady-state gain)")                                         \
  X(kkf_tv, kkf, 0, plain, "rkse_f_kkf_step (kkf, time-varying gain)")                                      \
  X(kkf_bias, kkf_bias, 0, plain, "rkse_f_kkf_bias_step (kkf with its bias state, steady-state gain)")      \
  X(kkf_bias_tv, kkf_bias, 0, plain, "rkse_f_kkf_bias_step (kkf with its bias state, time-varying gain)")   \
  X(pll, pll, 0, plain, "rkse_f_pll_step (pll)")                                                            \
  X(diff, diff, 0, plain, "rkse_f_diff_step (diff)")

/* rkse_f_<obj>_configure(e, &rkse_tv_est_<name>_<obj>) (with the reset mode for the kinematic one). */
#define TV_CONFIGURE(name, obj, MODE, e) TV_CONFIGURE_##obj(e, &rkse_tv_est_##name##_##obj, MODE)
#define TV_CONFIGURE_estimator(e, c, mode) rkse_f_estimator_configure(e, c, mode)
#define TV_CONFIGURE_crossing(e, c, mode) rkse_f_crossing_configure(e, c)
#define TV_CONFIGURE_bias(e, c, mode) rkse_f_bias_configure(e, c)
#define TV_CONFIGURE_kkf(e, c, mode) rkse_f_kkf_configure(e, c)
#define TV_CONFIGURE_kkf_bias(e, c, mode) rkse_f_kkf_bias_configure(e, c)
#define TV_CONFIGURE_pll(e, c, mode) rkse_f_pll_configure(e, c)
#define TV_CONFIGURE_diff(e, c, mode) rkse_f_diff_configure(e, c)

/* The step of sample *in (a const rkse_tv_est_in*) at the nominal period (TV_STEP) or after
 * in->h_s (TV_STEP_H). */
#define TV_STEP(obj, kind, e, in) TV_STEP_##kind(obj, e, in)
#define TV_STEP_H(obj, kind, e, in) TV_STEP_H_##kind(obj, e, in)
#define TV_STEP_plain(obj, e, in) rkse_f_##obj##_step(e, (in)->count, (in)->a_m_mps2)
#define TV_STEP_H_plain(obj, e, in) rkse_f_##obj##_step_h(e, (in)->count, (in)->a_m_mps2, (in)->h_s)
#define TV_STEP_edge(obj, e, in) rkse_f_##obj##_step_edge(e, (in)->count, (in)->a_m_mps2, (in)->edge_age_s)
#define TV_STEP_H_edge(obj, e, in) rkse_f_##obj##_step_edge_h(e, (in)->count, (in)->a_m_mps2, (in)->edge_age_s, (in)->h_s)

#endif

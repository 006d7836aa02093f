// Banks of estimators stepped together: N kinematic estimators (SSE and RKSE, each lane with its
// own coefficients, form, transition rule, reset mode and reset interval) or N steady-state
// kinematic Kalman filters, all fed the same sample (count, a_m and optionally an off-nominal
// period h). The state is held in structure-of-arrays form and one loop over the lanes does a
// step, every reset written as a select (docs/architecture.md, "Estimator banks";
// docs/performance.md has the figures).
//
// Semantics: lane i of a bank gives the same numbers as a KinematicEstimator<S> (Kkf<S>)
// configured with lane i's coefficients and fed the same calls, bit for bit when the scalar object
// is compiled without FMA contraction (tests/core/bank_test.cpp checks 1e6 samples). The discrete
// step, the resets and the count + offset anchoring are those of kinematic_estimator.hpp and
// kalman_estimator.hpp; what can be shared (validation, the transitions for an off-nominal period,
// the reset clock) is called from there, not copied. The count is shared: every lane sees the same
// encoder, so every lane's anchor is the latest count.
//
// Real-time rules as everywhere in the core: no heap (a bank is a fixed-capacity object; put a
// large one where the caller wants it, e.g. std::make_unique), noexcept, never NaN/Inf (a lane
// whose state overflows falls back to the reading at rest, counted in BankStatus::fallbacks).
//
// Vectorisation: the loop is written on GCC vector types (vector_size; GCC and clang), W lanes per
// operation, so that it is vectorised whatever the auto-vectoriser makes of the selects. The
// portable copy uses 16-byte vectors (SSE2 on x86-64, NEON or scalar code elsewhere); with GCC on
// x86-64 two more copies are compiled for AVX2 (32 bytes) and AVX-512 (64 bytes) by target
// attributes, with no -march flag for the rest of the program, and the widest the CPU runs is
// chosen at construction (use_kernel() selects one; the results are the same). Other compilers
// get the same code with W = 1. GCC and clang compile the loops without FMA contraction whatever
// the flags; with another compiler, build without it (as rkse_sim's users are) for the same bits.
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include "rkse/detail/count_delta.hpp"
#include "rkse/detail/period.hpp"
#include "rkse/kalman_estimator.hpp"
#include "rkse/kinematic_estimator.hpp"
#include "rkse/quantizer.hpp"
#include "rkse/status.hpp"

#if defined(__GNUC__)
#define RKSE_BANK_SIMD 1
#define RKSE_BANK_INLINE __attribute__((always_inline)) inline
#else
#define RKSE_BANK_INLINE inline
#endif
#if defined(__GNUC__) && !defined(__clang__)
// The lanes' arithmetic rounds like the scalar estimators': no a*b+c fused into an FMA, even in
// the AVX-512 copy (AVX-512F implies FMA) or under -march flags that have one.
#define RKSE_BANK_NO_CONTRACT __attribute__((optimize("fp-contract=off")))
#define RKSE_BANK_NO_CONTRACT_BODY
#if defined(__x86_64__) && !defined(RKSE_BANK_NO_CLONES)
#define RKSE_BANK_X86_CLONES 1
#define RKSE_BANK_AVX2 __attribute__((target("avx2"), optimize("fp-contract=off")))
#define RKSE_BANK_AVX512 __attribute__((target("avx512f,avx512vl,avx512dq,avx512bw"), optimize("fp-contract=off")))
#endif
#elif defined(__clang__)
#define RKSE_BANK_NO_CONTRACT
#define RKSE_BANK_NO_CONTRACT_BODY _Pragma("clang fp contract(off)")
#else
#define RKSE_BANK_NO_CONTRACT
#define RKSE_BANK_NO_CONTRACT_BODY
#endif

namespace rkse {

/// What one step of a bank did, over all lanes.
struct BankStatus {
  /// The union of what each lane's scalar estimator would have returned for this sample
  /// (transition_reset, saturation_reset, multi_level_jump, input_rejected, rediscretized,
  /// not_initialized, state_fallback), or step_rejected alone when the sample was refused.
  Status flags = Status::ok;
  std::uint32_t transition_resets = 0;  // lanes reset by eq. (26) in this sample
  std::uint32_t saturation_resets = 0;  // lanes clamped by eq. (27) in this sample
  std::uint32_t fallbacks = 0;          // lanes whose state overflowed and fell back to the reading at rest
};

/// Which copy of a bank's loop runs.
enum class BankKernel : std::uint8_t {
  portable = 0,  // 16-byte vectors as the program's target compiles them (SSE2 on x86-64)
  avx2 = 1,      // 32-byte vectors (GCC on x86-64, CPU with AVX2)
  avx512 = 2,    // 64-byte vectors (GCC on x86-64, CPU with AVX-512 F/VL/DQ/BW)
};

namespace detail {

/// Whether the copy `k` of the bank loops exists in this build and this CPU runs it.
inline bool bank_kernel_available(BankKernel k) noexcept {
  switch (k) {
    case BankKernel::portable: return true;
#ifdef RKSE_BANK_X86_CLONES
    case BankKernel::avx2: return __builtin_cpu_supports("avx2");
    case BankKernel::avx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
             __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw");
#endif
    default: return false;
  }
}

/// Lanes are stored in arrays padded to a whole number of 64-byte vectors; the lanes past
/// size() hold zero coefficients and state, which stay zero and never reset.
template <class S, std::size_t N>
constexpr std::size_t bank_padded(std::size_t n = N) noexcept {
  return (n + 64 / sizeof(S) - 1) / (64 / sizeof(S)) * (64 / sizeof(S));
}

/// W lanes of S as one value: a GCC vector of `Bytes` bytes, or S itself (W = 1) without them.
/// `a < b ? x : y` selects per lane. Masks are never kept as values (GCC 12 lowers an AVX-512
/// comparison kept as an integer vector element by element): a flag is an S of 0 or 1, counts
/// are sums of such flags (exact), and "not finite" is a NaN in the sum of x - x.
#ifdef RKSE_BANK_SIMD
template <class S, int Bytes>
struct BankPack {
  typedef S V __attribute__((vector_size(Bytes), may_alias));
  static constexpr std::size_t W = Bytes / sizeof(S);
  static RKSE_BANK_INLINE const V& at(const S* p) noexcept { return *reinterpret_cast<const V*>(p); }
  static RKSE_BANK_INLINE V& at(S* p) noexcept { return *reinterpret_cast<V*>(p); }
  /// The sum of the lanes of a count (whole numbers far below 2^24: exact in any order).
  static RKSE_BANK_INLINE std::int32_t sum(const V& c) noexcept {
    S s = 0;
    for (std::size_t j = 0; j < W; ++j) s += c[j];
    return static_cast<std::int32_t>(s);
  }
  /// Whether a sum of x - x has met a non-finite x (then it is NaN in that lane).
  static RKSE_BANK_INLINE bool any_nonfinite(const V& z) noexcept {
    bool b = false;
    for (std::size_t j = 0; j < W; ++j) b = b || z[j] != 0;
    return b;
  }
};
#else
template <class S, int Bytes>
struct BankPack {
  using V = S;
  static constexpr std::size_t W = 1;
  static const V& at(const S* p) noexcept { return *p; }
  static V& at(S* p) noexcept { return *p; }
  static std::int32_t sum(const V& c) noexcept { return static_cast<std::int32_t>(c); }
  static bool any_nonfinite(const V& z) noexcept { return z != 0; }
};
#endif

/// Lanes' transitions over one period, structure of arrays (KinematicTransition per lane), the
/// period each lane's reset clock advances by, and that of the bank's shared clock.
template <class S, std::size_t P>
struct KinematicTransitions {
  alignas(64) S p00[P], p01[P], p10[P], p11[P], g0[P], g1[P];
  alignas(64) S jump_y[P], jump_v[P];
  alignas(64) S clock_s[P];
  S shared_clock_s;  // (no initialiser: the struct stays trivial, the bank value-initialises it)
  void set(std::size_t i, const KinematicTransition<S>& t, S clock) noexcept {
    p00[i] = t.phi[0][0];
    p01[i] = t.phi[0][1];
    p10[i] = t.phi[1][0];
    p11[i] = t.phi[1][1];
    g0[i] = t.gamma[0];
    g1[i] = t.gamma[1];
    jump_y[i] = t.jump_y;
    jump_v[i] = t.jump_v;
    clock_s[i] = clock;
  }
};

/// The kinematic lanes' state and the constants of their resets, structure of arrays.
template <class S, std::size_t P>
struct KinematicLanes {
  alignas(64) S y[P], v[P], since[P];  // offset to the count (um), velocity (m/s), reset clock (s)
  alignas(64) S half[P], h2[P];        // Delta/2, H = [1; h2]
  alignas(64) S interval[P];           // T
  alignas(64) S due[P];                // saturation_due_s(T); +inf for an SSE lane (never due)
  alignas(64) S reset[P];              // 1: RKSE lane
  alignas(64) S due_now[P];            // 1: the lane's own clock made the saturation reset due now
  alignas(64) S tr_always[P];          // 1: RKSE lane with TransitionRule::boundary
  alignas(64) S tr_outside[P];         // 1: RKSE lane with TransitionRule::if_outside
  alignas(64) S current[P];            // 1: DiscreteForm::current (a count jump moves v too)
};

/// Which saturation resets (27) a sample has: none (no RKSE lane, or the bank's one reset clock
/// is not due), on every RKSE lane (that clock is due), or each lane by its own clock.
enum class BankSaturation : int { none, all, per_lane };

struct KinematicLoopCounts {
  std::int32_t transition = 0, saturation = 0;
  bool nonfinite = false;  // some lane's state is not finite (the caller falls it back)
};

// The lanes' own reset clocks for one sample (saturation_clock() without branches): due at
// T (1 - 1e-6), then back by T, restarted at 0 when that is not in [0, due) (h > T); T = 0 gives
// due and 0 every sample. due01[i] = 1 where the saturation reset is due.
template <int Bytes, class S, std::size_t P>
RKSE_BANK_INLINE void kinematic_bank_clocks(KinematicLanes<S, P>& l, const KinematicTransitions<S, P>& t,
                                            std::size_t n) noexcept {
  RKSE_BANK_NO_CONTRACT_BODY
  using Pk = BankPack<S, Bytes>;
  using V = typename Pk::V;
  const V zero{}, one = zero + S(1);
  for (std::size_t i = 0; i < n; i += Pk::W) {
    const V s = Pk::at(l.since + i) + Pk::at(t.clock_s + i);
    const V d = Pk::at(l.due + i);
    const V back = s - Pk::at(l.interval + i);
    // back in [0, d) ? back : 0, as two selects with different operands (GCC folds
    // c1 ? (c2 ? a : b) : b into one select on c1 & c2, which it lowers lane by lane for AVX-512).
    const V below_due = back < d ? back : -one;
    const V restarted = below_due >= S(0) ? below_due : zero;
    const V next = s >= d ? restarted : s;
    Pk::at(l.since + i) = next;
    // Due exactly when the clock was set back (restarted != s, as s > 0); not s >= d a second
    // time, for the same reason.
    Pk::at(l.due_now + i) = next != s ? one : zero;
  }
}

// One sample for the lanes [0, n) (n a multiple of 64 bytes of lanes): propagation,
// re-anchoring by `jump` levels (Dir: 0 no change, +1 up, -1 down), transition reset (26),
// saturation reset (27) where due01 is 1 (if Sat); KinematicEstimator::advance's arithmetic in
// its order, each `if` a select. Non-finite states are only detected here.
template <int Dir, bool Sat, int Bytes, class S, std::size_t P>
RKSE_BANK_INLINE KinematicLoopCounts kinematic_bank_loop(KinematicLanes<S, P>& l, const KinematicTransitions<S, P>& t,
                                                         std::size_t n, S u, S jump, const S* due01) noexcept {
  RKSE_BANK_NO_CONTRACT_BODY
  using Pk = BankPack<S, Bytes>;
  using V = typename Pk::V;
  const V zero{};
  V n_tr{}, n_sat{}, bad{};
  for (std::size_t i = 0; i < n; i += Pk::W) {
    const V y0 = Pk::at(l.y + i), v0 = Pk::at(l.v + i);
    V y = Pk::at(t.p00 + i) * y0 + Pk::at(t.p01 + i) * v0 + Pk::at(t.g0 + i) * u;
    V v = Pk::at(t.p10 + i) * y0 + Pk::at(t.p11 + i) * v0 + Pk::at(t.g1 + i) * u;
    if constexpr (Dir != 0) {
      const V hf = Pk::at(l.half + i);
      y = y - jump * Pk::at(t.jump_y + i);
      const V vj = v + jump * Pk::at(t.jump_v + i);
      v = Pk::at(l.current + i) != S(0) ? vj : v;
      // Reset to the boundary crossed: always (boundary rule), or only from the old side of it.
      const V b = Dir > 0 ? -hf : hf;
      const V tr = (Dir > 0 ? y < b : y > b) ? Pk::at(l.reset + i) : Pk::at(l.tr_always + i);
      const V vt = v - Pk::at(l.h2 + i) * (y - b);
      v = tr != S(0) ? vt : v;
      y = tr != S(0) ? b : y;
      n_tr += tr;
    }
    if constexpr (Sat) {
      const V due = Pk::at(due01 + i);
      const V hf = Pk::at(l.half + i);
      const V sat = y > hf ? hf : (y < -hf ? -hf : y);
      const V r = y - sat;
      const V sr = r != S(0) ? due : zero;
      const V vsat = v - Pk::at(l.h2 + i) * r;
      v = sr != S(0) ? vsat : v;
      y = sr != S(0) ? sat : y;
      n_sat += sr;
    }
    Pk::at(l.y + i) = y;
    Pk::at(l.v + i) = v;
    bad += (y - y) + (v - v);
  }
  return {Pk::sum(n_tr), Pk::sum(n_sat), Pk::any_nonfinite(bad)};
}

/// The Kalman lanes' model over one period (upper-left 2 x 2 of KalmanCoeffs' phi, gamma).
template <class S, std::size_t P>
struct KalmanTransitions {
  alignas(64) S p00[P], p01[P], p10[P], p11[P], g0[P], g1[P];
  void set(std::size_t i, const S (&phi)[3][3], const S (&gamma)[3]) noexcept {
    p00[i] = phi[0][0];
    p01[i] = phi[0][1];
    p10[i] = phi[1][0];
    p11[i] = phi[1][1];
    g0[i] = gamma[0];
    g1[i] = gamma[1];
  }
};

/// State and constants of the Kalman lanes (balanced units: um, um/s, um/s^2).
template <class S, std::size_t P>
struct KalmanLanes {
  alignas(64) S x0[P], x1[P];  // offset to the count (um), k_y v (um/s)
  alignas(64) S u[P];          // k_y a_m(k-1) held, um/s^2
  alignas(64) S ky[P], delta[P], k0[P], k1[P];
};

struct KalmanLoopCounts {
  std::int32_t rejected = 0;  // lanes that refused k_y a_m (not finite)
  bool nonfinite = false;     // some lane's state is not finite (the caller falls it back)
};

// One sample of steady-state Kalman lanes, KalmanEstimator::advance's arithmetic in its order:
// prediction with the held k_y a_m, the new input held (a non-finite k_y a_m refused per lane),
// re-anchoring by `jump` levels (Changed), correction with the innovation -x0.
template <bool Changed, int Bytes, class S, std::size_t P>
RKSE_BANK_INLINE KalmanLoopCounts kalman_bank_loop(KalmanLanes<S, P>& l, const KalmanTransitions<S, P>& t, std::size_t n,
                                                   S a_m, S jump) noexcept {
  RKSE_BANK_NO_CONTRACT_BODY
  using Pk = BankPack<S, Bytes>;
  using V = typename Pk::V;
  const V zero{}, one = zero + S(1);
  V n_rej{}, bad{};
  for (std::size_t i = 0; i < n; i += Pk::W) {
    const V x0 = Pk::at(l.x0 + i), x1 = Pk::at(l.x1 + i), u = Pk::at(l.u + i);
    // s = gamma u, then s += phi_ij x_j for j = 0, 1.
    V y = Pk::at(t.g0 + i) * u + Pk::at(t.p00 + i) * x0 + Pk::at(t.p01 + i) * x1;
    const V w = Pk::at(t.g1 + i) * u + Pk::at(t.p10 + i) * x0 + Pk::at(t.p11 + i) * x1;
    const V au = a_m * Pk::at(l.ky + i);
    const V finite_au = au - au;  // 0 when k_y a_m is finite, NaN otherwise
    Pk::at(l.u + i) = finite_au == S(0) ? au : u;  // held, or refused
    n_rej += finite_au == S(0) ? zero : one;
    if constexpr (Changed) y = y - jump * Pk::at(l.delta + i);
    const V innovation = -y;
    const V ya = y + Pk::at(l.k0 + i) * innovation, wa = w + Pk::at(l.k1 + i) * innovation;
    Pk::at(l.x0 + i) = ya;
    Pk::at(l.x1 + i) = wa;
    bad += (ya - ya) + (wa - wa);
  }
  return {Pk::sum(n_rej), Pk::any_nonfinite(bad)};
}

// The copies of the loops: one per vector width, each compiled for its instruction set.
#define RKSE_BANK_COPY(attr, name, bytes)                                                                     \
  template <int Dir, bool Sat, class S, std::size_t P>                                                       \
  attr KinematicLoopCounts kinematic_bank_##name(KinematicLanes<S, P>& l, const KinematicTransitions<S, P>& t, \
                                                 std::size_t n, S u, S jump, const S* due01) noexcept {       \
    return kinematic_bank_loop<Dir, Sat, bytes>(l, t, n, u, jump, due01);                                    \
  }                                                                                                           \
  template <class S, std::size_t P>                                                                          \
  attr void kinematic_clocks_##name(KinematicLanes<S, P>& l, const KinematicTransitions<S, P>& t,              \
                                    std::size_t n) noexcept {                                                 \
    kinematic_bank_clocks<bytes>(l, t, n);                                                                    \
  }                                                                                                           \
  template <bool Changed, class S, std::size_t P>                                                            \
  attr KalmanLoopCounts kalman_bank_##name(KalmanLanes<S, P>& l, const KalmanTransitions<S, P>& t,             \
                                           std::size_t n, S a_m, S jump) noexcept {                          \
    return kalman_bank_loop<Changed, bytes>(l, t, n, a_m, jump);                                             \
  }
RKSE_BANK_COPY(RKSE_BANK_NO_CONTRACT, portable, 16)
#ifdef RKSE_BANK_X86_CLONES
RKSE_BANK_COPY(RKSE_BANK_AVX2, avx2, 32)
RKSE_BANK_COPY(RKSE_BANK_AVX512, avx512, 64)
#endif
#undef RKSE_BANK_COPY

/// Sets the lanes whose state (a, b) is not finite to zero (the reading at rest); returns how
/// many there were.
template <class S>
inline std::uint32_t fall_back(S* a, S* b, std::size_t n) noexcept {
  std::uint32_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (std::isfinite(a[i]) && std::isfinite(b[i])) continue;
    a[i] = b[i] = 0;
    ++k;
  }
  return k;
}

/// What both banks share: the lane count, the shared anchor count, initialisation, which loop
/// copy runs, and the cache of the transitions for the last off-nominal period.
template <class S>
class BankBase {
 public:
  std::size_t size() const noexcept { return n_; }
  bool initialized() const noexcept { return initialized_; }
  /// The shared anchor count: the latest count of the encoder every lane sees.
  Count count() const noexcept { return count_; }
  /// Moves the anchor count by dc; every lane's estimate shifts by dc * Delta (a miscount
  /// recognised by the caller, as the scalar estimators' shift_count).
  Status shift_count(Count dc) noexcept { return shift_anchor(count_, dc); }

  /// Chooses the loop's copy; returns false (and keeps the current one) if this build or this
  /// CPU does not have it. The results are the same with every copy.
  bool use_kernel(BankKernel k) noexcept {
    if (!bank_kernel_available(k)) return false;
    kernel_ = k;
    return true;
  }
  BankKernel kernel() const noexcept { return kernel_; }

 protected:
  BankBase() noexcept {
    if (!use_kernel(BankKernel::avx512)) use_kernel(BankKernel::avx2);
  }
  /// Lanes were added or removed: the bank must be initialised again, the cache is stale.
  void lanes_changed() noexcept {
    initialized_ = false;
    offnominal_h_ = 0;
  }
  /// The off-nominal transitions for h, recomputed by set_lane(i, nominal) for every lane unless
  /// they are those of the last call; returns whether some lane's nominal period differs from h.
  template <class SetLane>
  bool prepare_offnominal(S h_s, SetLane&& set_lane) noexcept {
    if (h_s != offnominal_h_) {
      offnominal_any_ = false;
      for (std::size_t i = 0; i < n_; ++i) offnominal_any_ = !set_lane(i) || offnominal_any_;
      offnominal_h_ = h_s;
    }
    return offnominal_any_;
  }

  std::size_t n_ = 0;
  bool initialized_ = false;
  BankKernel kernel_ = BankKernel::portable;
  Count count_ = 0;
  S offnominal_h_ = 0;           // the period the off-nominal transitions are for; 0: none
  bool offnominal_any_ = false;  // some lane's nominal period differs from offnominal_h_
};

}  // namespace detail

/// N kinematic estimators (SSE or RKSE per lane) stepped together. Capacity N is fixed at compile
/// time; lanes are added with add() and numbered 0, 1, ... in that order.
template <class S, std::size_t N>
class KinematicBank : public detail::BankBase<S> {
  static_assert(std::is_floating_point<S>::value, "Scalar must be float or double");
  static_assert(N > 0, "capacity must be positive");
  using Base = detail::BankBase<S>;
  using Base::count_;
  using Base::initialized_;
  using Base::n_;
  static constexpr std::size_t kPadded = detail::bank_padded<S, N>();

 public:
  static constexpr std::size_t kCapacity = N;

  /// Appends a lane with the coefficients and mode a KinematicEstimator would take. Returns
  /// invalid_config, and adds nothing, if KinematicEstimator::configure would refuse c or the
  /// bank is full. The bank must be init()ed again after adding lanes.
  Status add(const EstimatorCoeffs<S>& c, ResetMode mode) noexcept {
    if (n_ == N || !detail::kinematic_coeffs_valid(c) || (mode != ResetMode::none && mode != ResetMode::reset))
      return Status::invalid_config;
    const std::size_t i = n_++;
    coeffs_[i] = c;
    mode_[i] = mode;
    const bool reset = mode == ResetMode::reset;
    nominal_.set(i, detail::nominal_transition(c), c.step_s);
    lanes_.half[i] = S(0.5) * c.delta_um;
    lanes_.h2[i] = c.h2;
    lanes_.interval[i] = c.reset_interval_s;
    lanes_.due[i] = reset ? detail::saturation_due_s(c.reset_interval_s) : std::numeric_limits<S>::infinity();
    lanes_.reset[i] = reset ? S(1) : S(0);
    lanes_.tr_always[i] = reset && c.transition == TransitionRule::boundary ? S(1) : S(0);
    lanes_.tr_outside[i] = reset && c.transition == TransitionRule::if_outside ? S(1) : S(0);
    lanes_.current[i] = c.form == DiscreteForm::current ? S(1) : S(0);
    if (reset) {
      // RKSE lanes with the same T and nominal h have reset clocks equal to the last bit: one
      // clock for all of them, advanced once per sample, while that holds.
      if (!any_reset_) {
        clock_interval_s_ = c.reset_interval_s;
        clock_step_s_ = c.step_s;
        shared_clock_ = true;
      } else if (c.reset_interval_s != clock_interval_s_ || c.step_s != clock_step_s_) {
        shared_clock_ = false;
      }
      any_reset_ = true;
    }
    nominal_.shared_clock_s = clock_step_s_;
    this->lanes_changed();
    return Status::ok;
  }

  /// Removes every lane.
  void clear() noexcept {
    std::memset(&lanes_, 0, sizeof lanes_);  // the padding lanes must be zero again
    std::memset(&nominal_, 0, sizeof nominal_);
    std::memset(&offnominal_, 0, sizeof offnominal_);
    n_ = 0;
    any_reset_ = shared_clock_ = false;
    clock_interval_s_ = clock_step_s_ = 0;
    this->lanes_changed();
  }

  /// State of every lane at t_0, as KinematicEstimator::init: offset y_off (um, relative to
  /// count*Delta), v (m/s), u0 the first input. invalid_config for an empty bank.
  Status init(Count count, S u0, S y_offset_um = 0, S v_mps = 0) noexcept {
    if (n_ == 0) return Status::invalid_config;
    Status st = Status::ok;
    if (!std::isfinite(y_offset_um) || !std::isfinite(v_mps)) st |= Status::input_rejected;
    const S y = std::isfinite(y_offset_um) ? y_offset_um : S(0);
    const S v = std::isfinite(v_mps) ? v_mps : S(0);
    for (std::size_t i = 0; i < n_; ++i) {
      lanes_.y[i] = y;
      lanes_.v[i] = v;
      lanes_.since[i] = 0;
    }
    since_s_ = 0;
    count_ = count;
    u_held_ = 0;
    if (std::isfinite(u0)) u_held_ = u0;
    else st |= Status::input_rejected;
    initialized_ = true;
    return st;
  }

  /// One sample at each lane's nominal period.
  BankStatus step(Count count, S u) noexcept { return advance(count, u, nominal_, Status::ok); }

  /// KinematicEstimator::saturate_now() on every RKSE lane: the saturation reset (27) now (after
  /// init(): the first reset at t = 0). The reset clocks are not moved. Once per run: a plain loop.
  BankStatus saturate_now() noexcept {
    BankStatus out;
    if (!initialized_) return out;
    for (std::size_t i = 0; i < n_; ++i) {
      if (mode_[i] != ResetMode::reset) continue;
      const S h = lanes_.half[i], y = lanes_.y[i];
      const S sat = y > h ? h : (y < -h ? -h : y);
      const S r = y - sat;
      if (r == 0) continue;
      lanes_.y[i] = sat;
      lanes_.v[i] -= lanes_.h2[i] * r;
      ++out.saturation_resets;
      out.flags |= Status::saturation_reset;
    }
    return out;
  }

  /// One sample after an arbitrary period h (s). A lane whose nominal period is within 1e-6 of h
  /// steps as at its nominal period; the others get Phi, Gamma (and K) recomputed for h, once
  /// for a run of samples with the same h. step_rejected unless h is finite and positive.
  BankStatus step(Count count, S u, S h_s) noexcept {
    if (!(std::isfinite(h_s) && h_s > 0)) return {Status::step_rejected, 0, 0, 0};
    const bool any = this->prepare_offnominal(h_s, [this, h_s](std::size_t i) {
      const EstimatorCoeffs<S>& c = coeffs_[i];
      const bool nominal = detail::is_nominal_period(h_s, c.step_s);
      offnominal_.set(i, nominal ? detail::nominal_transition(c) : detail::transition_over(c, h_s), nominal ? c.step_s : h_s);
      return nominal;
    });
    offnominal_.shared_clock_s = detail::is_nominal_period(h_s, clock_step_s_) ? clock_step_s_ : h_s;
    if (!any) return step(count, u);
    return advance(count, u, offnominal_, Status::rediscretized);
  }

  /// Lane i's y_hat - count*Delta, um.
  S y_offset_um(std::size_t i) const noexcept { return lanes_.y[i]; }
  /// Lane i's estimated position y_hat, um (double, the count's bits kept).
  double y_um(std::size_t i) const noexcept {
    return absolute_position(count_, lanes_.y[i], static_cast<double>(coeffs_[i].delta_um));
  }
  S v_mps(std::size_t i) const noexcept { return lanes_.v[i]; }
  /// The lanes' offsets (um) and velocities (m/s) as arrays of size() (valid until the next step).
  const S* y_offsets_um() const noexcept { return lanes_.y; }
  const S* velocities_mps() const noexcept { return lanes_.v; }
  const EstimatorCoeffs<S>& coeffs(std::size_t i) const noexcept { return coeffs_[i]; }
  ResetMode mode(std::size_t i) const noexcept { return mode_[i]; }
  /// Whether one reset clock serves every RKSE lane (all have the same T and nominal h): it is
  /// advanced once per sample instead of per lane.
  bool shares_reset_clock() const noexcept { return shared_clock_; }

 private:
  using Transitions = detail::KinematicTransitions<S, kPadded>;

#ifdef RKSE_BANK_X86_CLONES
#define RKSE_BANK_DISPATCH(f, ...)                                                                         \
  (this->kernel_ == BankKernel::avx512 ? detail::f##_avx512 __VA_ARGS__                                   \
                                       : this->kernel_ == BankKernel::avx2 ? detail::f##_avx2 __VA_ARGS__ \
                                                                           : detail::f##_portable __VA_ARGS__)
#else
#define RKSE_BANK_DISPATCH(f, ...) (detail::f##_portable __VA_ARGS__)
#endif
  template <int Dir, bool Sat>
  detail::KinematicLoopCounts run(const Transitions& t, S u, S jump, const S* due01) noexcept {
    const std::size_t n = detail::bank_padded<S, N>(n_);
    return RKSE_BANK_DISPATCH(kinematic_bank, <Dir, Sat>(lanes_, t, n, u, jump, due01));
  }
  template <int Dir>
  detail::KinematicLoopCounts run(detail::BankSaturation sat, const Transitions& t, S u, S jump) noexcept {
    using detail::BankSaturation;
    if (sat == BankSaturation::none) return run<Dir, false>(t, u, jump, nullptr);
    if (sat == BankSaturation::all) return run<Dir, true>(t, u, jump, lanes_.reset);
    const std::size_t n = detail::bank_padded<S, N>(n_);
    RKSE_BANK_DISPATCH(kinematic_clocks, (lanes_, t, n));
    return run<Dir, true>(t, u, jump, lanes_.due_now);
  }
#undef RKSE_BANK_DISPATCH

  BankStatus advance(Count count, S u, const Transitions& t, Status st) noexcept {
    if (!initialized_) return {init(count, u) | Status::not_initialized, 0, 0, 0};
    using detail::BankSaturation;
    BankSaturation sat = BankSaturation::none;
    if (any_reset_) {
      sat = BankSaturation::per_lane;
      if (shared_clock_)
        sat = detail::saturation_clock(since_s_, t.shared_clock_s, clock_interval_s_, detail::saturation_due_s(clock_interval_s_))
                  ? BankSaturation::all
                  : BankSaturation::none;
    }
    const S u_prev = u_held_;
    if (std::isfinite(u)) u_held_ = u;
    else st |= Status::input_rejected;
    const Count prev = count_;
    count_ = count;
    detail::KinematicLoopCounts c;
    if (count == prev) {
      c = run<0>(sat, t, u_prev, S(0));
    } else {
      const S jump = detail::count_delta<S>(count, prev);
      c = count > prev ? run<1>(sat, t, u_prev, jump) : run<-1>(sat, t, u_prev, jump);
      if (any_reset_ && (jump > S(1.5) || jump < S(-1.5))) st |= Status::multi_level_jump;
    }
    BankStatus out{st, static_cast<std::uint32_t>(c.transition), static_cast<std::uint32_t>(c.saturation), 0};
    if (c.transition) out.flags |= Status::transition_reset;
    if (c.saturation) out.flags |= Status::saturation_reset;
    // Never emit NaN/Inf: a state that overflowed (absurd inputs) falls back to the reading at
    // rest, as in KinematicEstimator.
    if (c.nonfinite) out.fallbacks = detail::fall_back(lanes_.y, lanes_.v, n_);
    if (out.fallbacks) out.flags |= Status::state_fallback;
    return out;
  }

  detail::KinematicLanes<S, kPadded> lanes_{};
  Transitions nominal_{};
  Transitions offnominal_{};  // for the period offnominal_h_
  EstimatorCoeffs<S> coeffs_[N]{};
  ResetMode mode_[N]{};
  bool any_reset_ = false;
  bool shared_clock_ = false;  // every RKSE lane has T = clock_interval_s_ and h = clock_step_s_
  S clock_interval_s_ = 0, clock_step_s_ = 0;
  S since_s_ = 0;  // the shared reset clock, as KinematicEstimator's
  S u_held_ = 0;
};

/// N steady-state kinematic Kalman filters (Kkf<S>, KalmanGainMode::steady_state) stepped
/// together, each with its own coefficients; same sample for all. Capacity N fixed at compile time.
template <class S, std::size_t N>
class KalmanBank : public detail::BankBase<S> {
  static_assert(std::is_floating_point<S>::value, "Scalar must be float or double");
  static_assert(N > 0, "capacity must be positive");
  using Base = detail::BankBase<S>;
  using Base::count_;
  using Base::initialized_;
  using Base::n_;
  static constexpr std::size_t kPadded = detail::bank_padded<S, N>();

 public:
  static constexpr std::size_t kCapacity = N;

  /// Appends a lane with the coefficients a Kkf<S> would take. invalid_config, and nothing added,
  /// if Kkf::configure would refuse c, c is in time-varying mode (not banked: its covariance is
  /// per lane), or the bank is full.
  Status add(const KalmanCoeffs<S>& c) noexcept {
    if (n_ == N || !detail::kalman_coeffs_valid(c) || c.mode != KalmanGainMode::steady_state) return Status::invalid_config;
    const std::size_t i = n_++;
    coeffs_[i] = c;
    nominal_.set(i, c.phi, c.gamma);
    lanes_.ky[i] = c.ky;
    lanes_.delta[i] = c.delta_um;
    lanes_.k0[i] = c.k[0];
    lanes_.k1[i] = c.k[1];
    this->lanes_changed();
    return Status::ok;
  }

  /// Removes every lane.
  void clear() noexcept {
    std::memset(&lanes_, 0, sizeof lanes_);  // the padding lanes must be zero again
    std::memset(&nominal_, 0, sizeof nominal_);
    std::memset(&offnominal_, 0, sizeof offnominal_);
    n_ = 0;
    this->lanes_changed();
  }

  /// State of every lane at t_0, as Kkf::init: offset (um, relative to count*Delta), v (m/s),
  /// a_m0 the first input. invalid_config for an empty bank.
  Status init(Count count, S a_m0, S y_offset_um = 0, S v_mps = 0) noexcept {
    if (n_ == 0) return Status::invalid_config;
    Status st = Status::ok;
    for (std::size_t i = 0; i < n_; ++i) {
      const S w = v_mps * lanes_.ky[i];
      const S u = a_m0 * lanes_.ky[i];
      lanes_.x0[i] = std::isfinite(y_offset_um) ? y_offset_um : S(0);
      lanes_.x1[i] = std::isfinite(w) ? w : S(0);
      lanes_.u[i] = std::isfinite(u) ? u : S(0);
      if (!std::isfinite(y_offset_um) || !std::isfinite(w) || !std::isfinite(u)) st |= Status::input_rejected;
    }
    count_ = count;
    initialized_ = true;
    return st;
  }

  /// One sample at each lane's nominal period.
  BankStatus step(Count count, S a_m) noexcept { return advance(count, a_m, nominal_, Status::ok); }

  /// One sample after an arbitrary period h (s): Phi and Gamma recomputed for the lanes whose
  /// nominal period differs (the steady-state gain is kept, as in Kkf).
  BankStatus step(Count count, S a_m, S h_s) noexcept {
    if (!(std::isfinite(h_s) && h_s > 0)) return {Status::step_rejected, 0, 0, 0};
    const bool any = this->prepare_offnominal(h_s, [this, h_s](std::size_t i) {
      const KalmanCoeffs<S>& c = coeffs_[i];
      if (detail::is_nominal_period(h_s, c.step_s)) {
        offnominal_.set(i, c.phi, c.gamma);
        return true;
      }
      S phi[3][3], gamma[3], q[3][3];
      detail::kalman_discretize(h_s, c.q_w, c.q_beta, c.noise_held > S(0.5), phi, gamma, q);
      offnominal_.set(i, phi, gamma);
      return false;
    });
    if (!any) return step(count, a_m);
    return advance(count, a_m, offnominal_, Status::rediscretized);
  }

  /// Lane i's y_hat - count*Delta, um.
  S y_offset_um(std::size_t i) const noexcept { return lanes_.x0[i]; }
  /// Lane i's estimated position y_hat, um (double, the count's bits kept).
  double y_um(std::size_t i) const noexcept {
    return absolute_position(count_, lanes_.x0[i], static_cast<double>(lanes_.delta[i]));
  }
  S v_mps(std::size_t i) const noexcept { return lanes_.x1[i] / lanes_.ky[i]; }
  const KalmanCoeffs<S>& coeffs(std::size_t i) const noexcept { return coeffs_[i]; }

 private:
  using Transitions = detail::KalmanTransitions<S, kPadded>;

  template <bool Changed>
  detail::KalmanLoopCounts run(const Transitions& t, S a_m, S jump) noexcept {
    const std::size_t n = detail::bank_padded<S, N>(n_);
#ifdef RKSE_BANK_X86_CLONES
    if (this->kernel_ == BankKernel::avx512) return detail::kalman_bank_avx512<Changed>(lanes_, t, n, a_m, jump);
    if (this->kernel_ == BankKernel::avx2) return detail::kalman_bank_avx2<Changed>(lanes_, t, n, a_m, jump);
#endif
    return detail::kalman_bank_portable<Changed>(lanes_, t, n, a_m, jump);
  }

  BankStatus advance(Count count, S a_m, const Transitions& t, Status st) noexcept {
    if (!initialized_) return {init(count, a_m) | Status::not_initialized, 0, 0, 0};
    const Count prev = count_;
    count_ = count;
    const detail::KalmanLoopCounts c =
        count == prev ? run<false>(t, a_m, S(0)) : run<true>(t, a_m, detail::count_delta<S>(count, prev));
    BankStatus out{st, 0, 0, 0};
    if (c.nonfinite) out.fallbacks = detail::fall_back(lanes_.x0, lanes_.x1, n_);  // as Kkf: to the reading at rest
    if (c.rejected) out.flags |= Status::input_rejected;
    if (out.fallbacks) out.flags |= Status::state_fallback;
    return out;
  }

  detail::KalmanLanes<S, kPadded> lanes_{};
  Transitions nominal_{};
  Transitions offnominal_{};  // for the period offnominal_h_
  KalmanCoeffs<S> coeffs_[N]{};
};

}  // namespace rkse

// What a coefficient field list (rkse/estimator_fields.h, rkse/control_fields.h) generates in
// C++: the struct's members and two functions over them, one macro each, so that every list gets
// the same code:
//   RKSE_DETAIL_FIELD_MEMBERS(LIST)   the members, in a struct template with Scalar S
//   RKSE_DETAIL_FIELD_FUNCTIONS(LIST, Struct, copy_name)
//     visit_fields(c, v): v.scalar(name, x), v.vector(name, array), v.matrix(name, array2d) or
//                         v.choice(name, enumeration) for every field of c (a Struct<S>), in the
//                         list's order: one overloaded name for every list (the validation's
//                         finite check, the C-header emitter, the tests' field-by-field checks);
//     copy_name<To, From, ToScalar>(to, from): every field of `from` into `to` (any two structs
//                         with the list's names: C and C++, double and float);
//     copy_fields(to, from): the same into a Struct<S>, one overloaded name for every list (the
//                         C API's copies from its C structs, the float conversions);
//     copy_fields_to(to, from): the same from a Struct<S> into any struct with the list's names
//                         (its scalar that of its step_s: every list has one).
//   fields_finite(c): every number of c finite (the first check of every configure()).
#pragma once
#include <cmath>
#include <cstddef>
#include <type_traits>

#define RKSE_DETAIL_MAT_identity2 {{1, 0}, {0, 1}}
#define RKSE_DETAIL_MAT_identity3 {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}
#define RKSE_DETAIL_MAT_zero2 {}
#define RKSE_DETAIL_MAT_zero3 {}

#define RKSE_DETAIL_M_SCALAR(name, def, doc) S name = S(def);
#define RKSE_DETAIL_M_VECTOR(name, n, doc) S name[n] = {};
#define RKSE_DETAIL_M_MATRIX(name, n, def, doc) S name[n][n] = RKSE_DETAIL_MAT_##def##n;
#define RKSE_DETAIL_M_CHOICE(name, type, def, doc) type name = type::def;
#define RKSE_DETAIL_FIELD_MEMBERS(LIST) \
  LIST(RKSE_DETAIL_M_SCALAR, RKSE_DETAIL_M_VECTOR, RKSE_DETAIL_M_MATRIX, RKSE_DETAIL_M_CHOICE)

#define RKSE_DETAIL_V_SCALAR(name, def, doc) v.scalar(#name, c.name);
#define RKSE_DETAIL_V_VECTOR(name, n, doc) v.vector(#name, c.name);
#define RKSE_DETAIL_V_MATRIX(name, n, def, doc) v.matrix(#name, c.name);
#define RKSE_DETAIL_V_CHOICE(name, type, def, doc) v.choice(#name, c.name);

#define RKSE_DETAIL_C_SCALAR(name, def, doc) to.name = static_cast<ToScalar>(from.name);
#define RKSE_DETAIL_C_VECTOR(name, n, doc) \
  for (int i = 0; i < n; ++i) to.name[i] = static_cast<ToScalar>(from.name[i]);
#define RKSE_DETAIL_C_MATRIX(name, n, def, doc) \
  for (int i = 0; i < n; ++i)                   \
    for (int j = 0; j < n; ++j) to.name[i][j] = static_cast<ToScalar>(from.name[i][j]);
#define RKSE_DETAIL_C_CHOICE(name, type, def, doc) to.name = static_cast<decltype(to.name)>(from.name);

#define RKSE_DETAIL_FIELD_FUNCTIONS(LIST, Struct, copy_name)                                            \
  template <class S, class V>                                                                          \
  void visit_fields(const Struct<S>& c, V&& v) {                                                       \
    LIST(RKSE_DETAIL_V_SCALAR, RKSE_DETAIL_V_VECTOR, RKSE_DETAIL_V_MATRIX, RKSE_DETAIL_V_CHOICE)       \
  }                                                                                                    \
  template <class To, class From, class ToScalar>                                                      \
  void copy_name(To& to, const From& from) noexcept {                                                  \
    LIST(RKSE_DETAIL_C_SCALAR, RKSE_DETAIL_C_VECTOR, RKSE_DETAIL_C_MATRIX, RKSE_DETAIL_C_CHOICE)       \
  }                                                                                                    \
  template <class S, class From>                                                                       \
  void copy_fields(Struct<S>& to, const From& from) noexcept {                                         \
    copy_name<Struct<S>, From, S>(to, from);                                                           \
  }                                                                                                    \
  template <class To, class S>                                                                         \
  void copy_fields_to(To& to, const Struct<S>& from) noexcept {                                        \
    copy_name<To, Struct<S>, std::remove_cv_t<std::remove_reference_t<decltype(to.step_s)>>>(to, from); \
  }

namespace rkse::detail {

/// The visitor of fields_finite: every number finite.
struct FiniteFields {
  bool ok = true;
  template <class S>
  void scalar(const char*, S x) noexcept {
    ok = ok && std::isfinite(x);
  }
  template <class S, std::size_t N>
  void vector(const char*, const S (&x)[N]) noexcept {
    for (std::size_t i = 0; i < N; ++i) ok = ok && std::isfinite(x[i]);
  }
  template <class S, std::size_t N>
  void matrix(const char*, const S (&x)[N][N]) noexcept {
    for (std::size_t i = 0; i < N; ++i) vector(nullptr, x[i]);
  }
  template <class E>
  void choice(const char*, E) noexcept {}
};

/// Whether every number of the coefficient struct c (any struct with visit_fields) is finite.
template <class C>
bool fields_finite(const C& c) noexcept {
  FiniteFields f;
  visit_fields(c, f);
  return f.ok;
}

}  // namespace rkse::detail

// What a coefficient field list (rkse/estimator_fields.h) generates in C++: the struct's members
// and two functions over them, one macro each, so that every list gets the same code:
//   RKSE_DETAIL_FIELD_MEMBERS(LIST)   the members, in a struct template with Scalar S
//   RKSE_DETAIL_FIELD_FUNCTIONS(LIST, Struct, for_each_name, copy_name)
//     for_each_name(c, f, g): f(name, value) for every scalar (arrays element by element),
//                             g(name, unsigned) for every enumeration, in the list's order;
//     copy_name<To, From, ToScalar>(to, from): every field of `from` into `to` (any two structs
//                             with the list's names: C and C++, double and float).
#pragma once

#define RKSE_DETAIL_M_SCALAR(name, def, doc) S name = S(def);
#define RKSE_DETAIL_M_VECTOR(name, n, doc) S name[n] = {};
#define RKSE_DETAIL_M_MATRIX(name, n, doc) S name[n][n] = {{1, 0}, {0, 1}};
#define RKSE_DETAIL_M_CHOICE(name, type, def, doc) type name = type::def;
#define RKSE_DETAIL_FIELD_MEMBERS(LIST) \
  LIST(RKSE_DETAIL_M_SCALAR, RKSE_DETAIL_M_VECTOR, RKSE_DETAIL_M_MATRIX, RKSE_DETAIL_M_CHOICE)

#define RKSE_DETAIL_F_SCALAR(name, def, doc) f(#name, c.name);
#define RKSE_DETAIL_F_VECTOR(name, n, doc) \
  for (int i = 0; i < n; ++i) f(#name, c.name[i]);
#define RKSE_DETAIL_F_MATRIX(name, n, doc) \
  for (int i = 0; i < n; ++i)              \
    for (int j = 0; j < n; ++j) f(#name, c.name[i][j]);
#define RKSE_DETAIL_F_CHOICE(name, type, def, doc) g(#name, static_cast<unsigned>(c.name));

#define RKSE_DETAIL_C_SCALAR(name, def, doc) to.name = static_cast<ToScalar>(from.name);
#define RKSE_DETAIL_C_VECTOR(name, n, doc) \
  for (int i = 0; i < n; ++i) to.name[i] = static_cast<ToScalar>(from.name[i]);
#define RKSE_DETAIL_C_MATRIX(name, n, doc) \
  for (int i = 0; i < n; ++i)              \
    for (int j = 0; j < n; ++j) to.name[i][j] = static_cast<ToScalar>(from.name[i][j]);
#define RKSE_DETAIL_C_CHOICE(name, type, def, doc) to.name = static_cast<decltype(to.name)>(from.name);

#define RKSE_DETAIL_FIELD_FUNCTIONS(LIST, Struct, for_each_name, copy_name)                            \
  template <class S, class F, class G>                                                                 \
  void for_each_name(const Struct<S>& c, F&& f, G&& g) {                                               \
    LIST(RKSE_DETAIL_F_SCALAR, RKSE_DETAIL_F_VECTOR, RKSE_DETAIL_F_MATRIX, RKSE_DETAIL_F_CHOICE)       \
  }                                                                                                    \
  template <class To, class From, class ToScalar>                                                      \
  void copy_name(To& to, const From& from) noexcept {                                                  \
    LIST(RKSE_DETAIL_C_SCALAR, RKSE_DETAIL_C_VECTOR, RKSE_DETAIL_C_MATRIX, RKSE_DETAIL_C_CHOICE)       \
  }

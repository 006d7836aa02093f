// rkse::design::to_float of a struct with a field list (rkse/estimator_fields.h,
// rkse/control_fields.h, rkse/guard_fields.h): every field rounded once from the double design,
// by the list's copy_fields (rkse/detail/field_list.hpp).
#pragma once

namespace rkse::design::detail {

template <template <class> class C>
C<float> float_fields(const C<double>& c) {
  C<float> f;
  copy_fields(f, c);
  return f;
}

}  // namespace rkse::design::detail

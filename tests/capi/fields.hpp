// Field-by-field comparison of coefficient structs through their field lists
// (rkse/detail/field_list.hpp): every number's bits and every enumeration, by name and in order.
#pragma once
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace rkse::capi_test {

template <class T>
std::uint64_t bits_of(T x) {
  std::uint64_t b = 0;
  std::memcpy(&b, &x, sizeof x);
  return b;
}

/// The fields of a coefficient struct as (name, bits) in the list's order (visit_fields).
struct FlatFields {
  std::vector<std::pair<std::string, std::uint64_t>> v;
  template <class S>
  void scalar(const char* name, S x) {
    v.emplace_back(name, bits_of(x));
  }
  template <class S, std::size_t N>
  void vector(const char* name, const S (&x)[N]) {
    for (std::size_t i = 0; i < N; ++i) scalar(name, x[i]);
  }
  template <class S, std::size_t N>
  void matrix(const char* name, const S (&x)[N][N]) {
    for (std::size_t i = 0; i < N; ++i) vector(name, x[i]);
  }
  template <class E>
  void choice(const char* name, E e) {
    v.emplace_back(name, static_cast<std::uint64_t>(e));
  }
};
template <class C>
std::vector<std::pair<std::string, std::uint64_t>> flat(const C& c) {
  FlatFields f;
  visit_fields(c, f);
  return f.v;
}

/// A C struct (from an emitted header, or filled by the test) has the bits of the C++ struct r:
/// copied into the C++ struct of the same scalar (exact), then compared field by field.
template <class CStruct, class Cxx>
void expect_same_fields(const CStruct& c, const Cxx& r) {
  Cxx x;
  copy_fields(x, c);
  EXPECT_EQ(flat(x), flat(r));
}

}  // namespace rkse::capi_test

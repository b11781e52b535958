// Internal: double-double numbers, a value as the unevaluated sum hi + lo of two doubles (about 32 decimal
// digits), from the error-free transformations of Knuth (two-sum) and of the fused multiply-add
// (two-product). What the harmonic potential is refined in: in a limb far from every source and sink it
// varies by less than a double's resolution of its value (harmonic_guidance.h). Requires IEEE arithmetic
// without value-changing optimizations (no -ffast-math).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_DOUBLE_DOUBLE_H
#define DIRFIELD_INTERNAL_DOUBLE_DOUBLE_H

#include <cmath>

namespace dirfield {
namespace internal {

/// hi + lo with |lo| at most half an ulp of hi.
struct Double_double {
  double hi = 0, lo = 0;

  Double_double() = default;
  Double_double(double value) : hi(value) {}  // NOLINT: a double is a double-double
  Double_double(double h, double l) : hi(h), lo(l) {}

  /// The nearest double.
  double value() const { return hi + lo; }
};

/// a + b exactly, for |a| >= |b|.
inline Double_double quick_two_sum(double a, double b) {
  const double s = a + b;
  return {s, b - (s - a)};
}

/// a + b exactly, as a double-double.
inline Double_double two_sum(double a, double b) {
  const double s = a + b, bb = s - a;
  return {s, (a - (s - bb)) + (b - bb)};
}

inline Double_double operator+(const Double_double& a, const Double_double& b) {
  const Double_double s = two_sum(a.hi, b.hi), t = two_sum(a.lo, b.lo);
  const Double_double u = quick_two_sum(s.hi, s.lo + t.hi);
  return quick_two_sum(u.hi, u.lo + t.lo);
}

inline Double_double operator-(const Double_double& a) { return {-a.hi, -a.lo}; }
inline Double_double operator-(const Double_double& a, const Double_double& b) { return a + -b; }

inline Double_double operator*(const Double_double& a, double b) {
  const double p = a.hi * b;
  return quick_two_sum(p, std::fma(a.hi, b, -p) + a.lo * b);
}

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_DOUBLE_DOUBLE_H

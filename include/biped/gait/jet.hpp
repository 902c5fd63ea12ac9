#pragma once
// A second-order forward-mode automatic-differentiation scalar: value and first
// and second derivatives with respect to one variable (time). The reference gait
// is written once in terms of Jet, which gives q_d, dq_d and ddq_d exactly (no
// finite differences) from the same formulas.
#include <cmath>

namespace biped {

struct Jet {
  double v = 0.0;   // value
  double d = 0.0;   // first derivative
  double dd = 0.0;  // second derivative

  constexpr Jet() = default;
  constexpr Jet(double value) : v(value) {}  // NOLINT: constants promote implicitly
  constexpr Jet(double value, double d1, double d2) : v(value), d(d1), dd(d2) {}
  static constexpr Jet variable(double x) { return Jet(x, 1.0, 0.0); }
};

inline Jet operator+(Jet a, Jet b) { return {a.v + b.v, a.d + b.d, a.dd + b.dd}; }
inline Jet operator-(Jet a, Jet b) { return {a.v - b.v, a.d - b.d, a.dd - b.dd}; }
inline Jet operator-(Jet a) { return {-a.v, -a.d, -a.dd}; }
inline Jet operator*(Jet a, Jet b) {
  return {a.v * b.v, a.d * b.v + a.v * b.d, a.dd * b.v + 2.0 * a.d * b.d + a.v * b.dd};
}
inline Jet operator/(Jet a, Jet b) {
  const double h = a.v / b.v;
  const double h1 = (a.d - h * b.d) / b.v;
  const double h2 = (a.dd - 2.0 * h1 * b.d - h * b.dd) / b.v;
  return {h, h1, h2};
}
inline Jet sin(Jet a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return {s, c * a.d, -s * a.d * a.d + c * a.dd};
}
inline Jet cos(Jet a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return {c, -s * a.d, -c * a.d * a.d - s * a.dd};
}
inline Jet sinh(Jet a) {
  const double s = std::sinh(a.v), c = std::cosh(a.v);
  return {s, c * a.d, s * a.d * a.d + c * a.dd};
}
inline Jet sqrt(Jet a) {
  const double r = std::sqrt(a.v);
  const double r1 = a.d / (2.0 * r);
  return {r, r1, (a.dd - 2.0 * r1 * r1) / (2.0 * r)};
}
// Defined for |a.v| < 1 (the derivative is infinite at +-1).
inline Jet acos(Jet a) {
  const double w = 1.0 - a.v * a.v;
  const double rs = 1.0 / std::sqrt(w);
  return {std::acos(a.v), -a.d * rs, -a.dd * rs - a.v * a.d * a.d * rs * rs * rs};
}
inline Jet atan2(Jet y, Jet x) {
  const double D = x.v * x.v + y.v * y.v;
  const double N = x.v * y.d - y.v * x.d;
  const double N1 = x.v * y.dd - y.v * x.dd;
  const double D1 = 2.0 * (x.v * x.d + y.v * y.d);
  return {std::atan2(y.v, x.v), N / D, (N1 * D - N * D1) / (D * D)};
}

}  // namespace biped

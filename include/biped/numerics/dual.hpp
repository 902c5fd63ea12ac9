#pragma once
// Forward-mode automatic differentiation with N directional derivatives at once:
// Dual<N> = (value, gradient in R^N), propagated by the chain rule through +, -,
// *, /, sin, cos, sqrt. The gait design (src/design/) evaluates its objective and
// constraints once with Dual<N> and gets the whole Jacobian with respect to its
// N unknowns, exactly (to rounding), from the model's templated kernels.
//
// A plain value type (no expression templates, zero-initialised): `auto x = a + b`
// holds a value, as the model's kernels assume, and `D{} + v` is v (lanes::splat).
// Comparisons look at the value only.
#include <array>
#include <cmath>

namespace biped {

template <int N>
struct Dual {
  double v = 0.0;
  std::array<double, N> d{};

  constexpr Dual() = default;
  constexpr Dual(double value) : v(value) {}  // NOLINT: constants promote implicitly
  // The unknown number i of N, at value x.
  static Dual variable(double x, int i) {
    Dual r(x);
    r.d[static_cast<std::size_t>(i)] = 1.0;
    return r;
  }

  Dual& operator+=(const Dual& b) {
    v += b.v;
    for (int i = 0; i < N; ++i) d[i] += b.d[i];
    return *this;
  }
  Dual& operator-=(const Dual& b) {
    v -= b.v;
    for (int i = 0; i < N; ++i) d[i] -= b.d[i];
    return *this;
  }
  Dual& operator*=(const Dual& b) { return *this = *this * b; }
  Dual& operator/=(const Dual& b) { return *this = *this / b; }

  friend Dual operator+(Dual a, const Dual& b) { return a += b; }
  friend Dual operator-(Dual a, const Dual& b) { return a -= b; }
  friend Dual operator-(Dual a) {
    a.v = -a.v;
    for (int i = 0; i < N; ++i) a.d[i] = -a.d[i];
    return a;
  }
  friend Dual operator*(const Dual& a, const Dual& b) {
    Dual r(a.v * b.v);
    for (int i = 0; i < N; ++i) r.d[i] = a.d[i] * b.v + a.v * b.d[i];
    return r;
  }
  friend Dual operator*(double a, Dual b) {
    b.v *= a;
    for (int i = 0; i < N; ++i) b.d[i] *= a;
    return b;
  }
  friend Dual operator*(Dual b, double a) { return a * b; }
  friend Dual operator/(const Dual& a, const Dual& b) {
    const double h = a.v / b.v;
    Dual r(h);
    for (int i = 0; i < N; ++i) r.d[i] = (a.d[i] - h * b.d[i]) / b.v;
    return r;
  }
  friend Dual operator/(Dual a, double b) { return (1.0 / b) * a; }
  friend Dual operator+(Dual a, double b) { return a.v += b, a; }
  friend Dual operator+(double b, Dual a) { return a.v += b, a; }
  friend Dual operator-(Dual a, double b) { return a.v -= b, a; }
  friend Dual operator-(double b, const Dual& a) { return -a + b; }

  friend bool operator<(const Dual& a, const Dual& b) { return a.v < b.v; }
  friend bool operator>(const Dual& a, const Dual& b) { return a.v > b.v; }
  friend bool operator<=(const Dual& a, const Dual& b) { return a.v <= b.v; }
  friend bool operator>=(const Dual& a, const Dual& b) { return a.v >= b.v; }

  // f(v) with f'(v) = df: the chain rule.
  Dual chain(double f, double df) const {
    Dual r(f);
    for (int i = 0; i < N; ++i) r.d[i] = df * d[i];
    return r;
  }
};

template <int N>
Dual<N> sin(const Dual<N>& a) {
  return a.chain(std::sin(a.v), std::cos(a.v));
}
template <int N>
Dual<N> cos(const Dual<N>& a) {
  return a.chain(std::cos(a.v), -std::sin(a.v));
}
template <int N>
Dual<N> sqrt(const Dual<N>& a) {
  const double r = std::sqrt(a.v);
  return a.chain(r, 0.5 / r);
}
template <int N>
Dual<N> abs(const Dual<N>& a) {
  return a.v < 0.0 ? -a : a;
}

// The value of a double or a Dual.
inline double value_of(double x) { return x; }
template <int N>
double value_of(const Dual<N>& x) {
  return x.v;
}

}  // namespace biped

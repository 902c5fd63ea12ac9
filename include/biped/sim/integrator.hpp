#pragma once
// The integrators of the closed loop. RK4, fixed step: the continuous
// single-support step (controller and adaptation inside every stage), the
// plant substeps of the sampled mode (torque held) and walking all take their
// steps through rk4_step(). CVODE's BDF, error-controlled (sim/adaptive.hpp):
// single support, continuous and sampled, its dense output sampled on the
// fixed grid t_k = k dt_s.
//
// The system is second order in the joints, q'' = a(t, q, q'), with an optional
// first-order state x' = f(t, q, q', x) beside it (the controller's adaptive
// state in continuous mode; empty when it is held over the step).
#include <span>
#include <string>
#include <vector>

#include "biped/model/types.hpp"

namespace biped {

// Selected by SimOptions::integrator and WalkOptions::integrator (walking: Rk4 only).
enum class Integrator { Rk4, CvodeBdf };
const char* to_string(Integrator i);
bool integrator_from_string(const std::string& s, Integrator& out);

// Scratch of rk4_step for an x of n values (allocated once, by the caller's constructor).
struct Rk4Work {
  std::vector<double> xt, k2, k3, k4;
  void resize(std::size_t n) {
    xt.assign(n, 0.0);
    k2.assign(n, 0.0);
    k3.assign(n, 0.0);
    k4.assign(n, 0.0);
  }
};

// One classical RK4 step of size h from (q, dq, x), its first stage (a1, f1)
// already evaluated there, into (q_out, dq_out, x_out); x_out may be x itself.
// `rhs` provides
//   void position(int k, const Vec5& q_k): stage k's (2..4) position, handed
//       over as soon as it is known, one stage before stage k is evaluated
//       (the closed loop takes its sines and cosines there: their latency then
//       overlaps the stage before instead of delaying stage k; same values);
//   Vec5 stage(int k, const Vec5& q_k, const Vec5& v_k, std::span<const double> x_k, std::span<double> f_k):
//       a at stage k (k = 2, 3 at t + h/2, k = 4 at t + h), writing f_k.
// Every value is computed by the same expressions in the same order as the
// textbook scheme (tests/test_plain_twin.cpp).
template <typename Rhs>
inline void rk4_step(Rhs& rhs, double h, const Vec5& q, const Vec5& dq, const Vec5& a1, std::span<const double> x,
                     std::span<const double> f1, Rk4Work& w, Vec5& q_out, Vec5& dq_out, std::span<double> x_out) {
  const std::size_t nx = x.size();
  auto axpy = [&](std::vector<double>& out, std::span<const double> k, double a) {
    for (std::size_t i = 0; i < nx; ++i) out[i] = x[i] + a * k[i];
  };
  axpy(w.xt, f1, 0.5 * h);
  const Vec5 q2 = q + 0.5 * h * dq, v2 = dq + 0.5 * h * a1;
  const Vec5 q3 = q + 0.5 * h * v2;
  rhs.position(2, q2);
  rhs.position(3, q3);
  const Vec5 a2 = rhs.stage(2, q2, v2, w.xt, w.k2);
  axpy(w.xt, w.k2, 0.5 * h);
  const Vec5 v3 = dq + 0.5 * h * a2;
  const Vec5 q4 = q + h * v3;
  rhs.position(4, q4);
  const Vec5 a3 = rhs.stage(3, q3, v3, w.xt, w.k3);
  axpy(w.xt, w.k3, h);
  const Vec5 v4 = dq + h * a3;
  const Vec5 a4 = rhs.stage(4, q4, v4, w.xt, w.k4);
  q_out = q + (h / 6.0) * (dq + 2.0 * v2 + 2.0 * v3 + v4);
  dq_out = dq + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
  for (std::size_t i = 0; i < nx; ++i) x_out[i] = x[i] + (h / 6.0) * (f1[i] + 2.0 * w.k2[i] + 2.0 * w.k3[i] + w.k4[i]);
}

}  // namespace biped

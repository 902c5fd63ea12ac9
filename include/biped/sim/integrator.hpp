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
#include "biped/numerics/fast_math_kernels.hpp"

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
// already evaluated there, into (q_out, dq_out, x_out), written once over the
// scalar: P is a five-vector of it (Vec5 for one robot; a lane vector per joint
// for several robots per step, sim/batch_lanes.inc), X the scalar of the
// first-order state x (nx values; xt, k2, k3, k4 its scratch). q_out and
// dq_out may be q and dq, x_out may be x. `rhs` provides
//   void position(int k, const P& q_k): stage k's (2..4) position, handed
//       over as soon as it is known, one stage before stage k is evaluated
//       (the closed loop takes its sines and cosines there: their latency then
//       overlaps the stage before instead of delaying stage k; same values);
//   P stage(int k, const P& q_k, const P& v_k, const X* x_k, X* f_k):
//       a at stage k (k = 2, 3 at t + h/2, k = 4 at t + h), writing f_k.
// Every value is computed by the same expressions in the same order as the
// textbook scheme (tests/test_plain_twin.cpp), element by element, so each
// instance rounds as the others do.
template <typename P, typename X, typename Rhs>
BIPED_KERNEL void rk4_step_of(Rhs& rhs, double h, const P& q, const P& dq, const P& a1, const X* x, const X* f1,
                              std::size_t nx, X* xt, X* k2, X* k3, X* k4, P& q_out, P& dq_out, X* x_out) {
  for (std::size_t i = 0; i < nx; ++i) xt[i] = x[i] + 0.5 * h * f1[i];
  P q2, v2, q3;
  for (int i = 0; i < 5; ++i) {
    q2[i] = q[i] + 0.5 * h * dq[i];
    v2[i] = dq[i] + 0.5 * h * a1[i];
  }
  for (int i = 0; i < 5; ++i) q3[i] = q[i] + 0.5 * h * v2[i];
  rhs.position(2, q2);
  rhs.position(3, q3);
  const P a2 = rhs.stage(2, q2, v2, xt, k2);
  for (std::size_t i = 0; i < nx; ++i) xt[i] = x[i] + 0.5 * h * k2[i];
  P v3, q4;
  for (int i = 0; i < 5; ++i) v3[i] = dq[i] + 0.5 * h * a2[i];
  for (int i = 0; i < 5; ++i) q4[i] = q[i] + h * v3[i];
  rhs.position(4, q4);
  const P a3 = rhs.stage(3, q3, v3, xt, k3);
  for (std::size_t i = 0; i < nx; ++i) xt[i] = x[i] + h * k3[i];
  P v4;
  for (int i = 0; i < 5; ++i) v4[i] = dq[i] + h * a3[i];
  const P a4 = rhs.stage(4, q4, v4, xt, k4);
  for (int i = 0; i < 5; ++i) {
    q_out[i] = q[i] + (h / 6.0) * (dq[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
    dq_out[i] = dq[i] + (h / 6.0) * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i]);
  }
  for (std::size_t i = 0; i < nx; ++i) x_out[i] = x[i] + (h / 6.0) * (f1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

// rk4_step_of for one robot: Vec5, x in spans, the scratch in w. `rhs`'s
// stage takes x_k and f_k as spans (std::span<const double>, std::span<double>).
template <typename Rhs>
inline void rk4_step(Rhs& rhs, double h, const Vec5& q, const Vec5& dq, const Vec5& a1, std::span<const double> x,
                     std::span<const double> f1, Rk4Work& w, Vec5& q_out, Vec5& dq_out, std::span<double> x_out) {
  const std::size_t nx = x.size();
  struct Spans {
    Rhs& r;
    std::size_t n;
    void position(int k, const Vec5& qk) { r.position(k, qk); }
    Vec5 stage(int k, const Vec5& qk, const Vec5& vk, const double* xk, double* fk) {
      return r.stage(k, qk, vk, std::span<const double>(xk, n), std::span<double>(fk, n));
    }
  } spans{rhs, nx};
  rk4_step_of(spans, h, q, dq, a1, x.data(), f1.data(), nx, w.xt.data(), w.k2.data(), w.k3.data(), w.k4.data(), q_out,
              dq_out, x_out.data());
}

}  // namespace biped

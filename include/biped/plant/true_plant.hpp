#pragma once
// The simulated "true" robot (docs/MODEL.md §4):
//   Hbar(q,t) q_dd + Bbar + Gbar = tau_q - tau_d(t),
// and the uncertainty it represents relative to the nominal model,
//   q_dd = H^-1 (tau_q - B - G) + Upsilon,
//   Upsilon = Hbar^-1 (tau_q - tau_d - Bbar - Gbar) - H^-1 (tau_q - B - G)
// (the paper's eq. 5 has sign and inverse typos; this is its corrected form).
#include "biped/model/model.hpp"
#include "biped/model/relative.hpp"
#include "biped/plant/uncertainty.hpp"

namespace biped {

class TruePlant {
 public:
  TruePlant(const ModelParams& nominal, const UncertaintyLaw& law);  // throws InvalidModel

  const ModelParams& nominal_params() const { return nominal_; }
  const UncertaintyLaw& law() const { return law_; }

  // The true robot's model at time t (differs from model_at(0) only when the torso mass varies).
  Model model_at(double t) const;
  // Its inertial constants at time t without building a Model (no allocation):
  // they are affine in the torso mass, so this is a blend of two precomputed sets.
  Model::Inertial inertial_at(double t) const;
  // What inertial_at blends: at t the torso mass is m3(t) = torso_mass_base() (1 + a sin(2 pi t / P))
  // (a, P of law()) and the constants are inertial_at(0) + (m3(t) - torso_mass_base()) torso_mass_slope().
  double torso_mass_base() const { return torso_mass_base_; }
  const Model::Inertial& torso_mass_slope() const { return d_inertial_dm3_; }
  double gravity() const { return constant_model_.params().gravity_mps2; }
  // The true robot at t = 0 (kinematics; lengths do not vary in time).
  const Model& model_at_zero() const { return constant_model_; }
  Vec5 disturbance(double t) const { return law_.disturbance_torque(t); }

  // True relative dynamics at (q, dq, t) sharing a precomputed Trig of theta = S q.
  void relative_dynamics(const Trig& trig, const Vec5& dq, double t, RelativeDynamics& out) const;
  // The same with the inertial constants at t already evaluated (inertial_at(t)).
  void relative_dynamics(const Trig& trig, const Vec5& dq, const Model::Inertial& inertial_t,
                         RelativeDynamics& out) const;

  // True acceleration q_dd under joint-space torque tau_q (row 0 must be 0 for a real robot).
  Vec5 acceleration(const Vec5& q, const Vec5& dq, const Vec5& tau_q, double t) const;

  // Upsilon at (q, dq, tau_q, t) against the given nominal model.
  Vec5 uncertainty(const Model& nominal, const Vec5& q, const Vec5& dq, const Vec5& tau_q, double t) const;

 private:
  ModelParams nominal_;
  UncertaintyLaw law_;
  Model constant_model_;  // used when the law is not time-varying
  // Torso mass without the time-varying factor, and d(constants)/d(torso mass).
  double torso_mass_base_ = 0.0;
  Model::Inertial d_inertial_dm3_{};
};

}  // namespace biped

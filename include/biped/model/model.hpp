#pragma once
// The single-support 5-link biped in absolute angles (docs/MODEL.md §1-2):
//   H(theta) theta_dd + B(theta, theta_d) + G(theta) = tau_theta.
//
// theta_1..3 (indices 0..2) are measured from the upward vertical, theta_4..5
// (indices 3..4) from the downward vertical; positive moves the link's far end
// to +x. The stance foot is pinned at the origin.
//
// `Model` is immutable and cheap to copy (a few dozen doubles, no heap): the
// controller's nominal model and the simulated true plant are two Models.
// Every evaluation can take a precomputed `Trig` so the nominal and the true
// model at the same state share one set of sines and cosines.
#include <stdexcept>

#include "biped/model/params.hpp"
#include "biped/model/types.hpp"

namespace biped {

// Thrown for parameters that cannot describe a physical robot.
class InvalidModel : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// sin/cos of the five absolute angles.
struct Trig {
  Vec5 s;
  Vec5 c;
  static Trig of(const Vec5& theta);
};

// H theta_dd + B + G = tau, all in absolute angles.
struct Dynamics {
  Mat5 H;
  Vec5 B;
  Vec5 G;
};

// Points of the robot whose positions and Jacobians the model provides.
enum class Point { StanceFoot, StanceKnee, Hip, TorsoTop, SwingKnee, SwingFoot, Com };

// +1 for links whose angle is measured from the upward vertical (0..2), -1 for
// the swing leg (3, 4): a link's far end is at (sin theta, sign * cos theta) * l
// from its near end.
inline constexpr double kLinkUp[5] = {1.0, 1.0, 1.0, -1.0, -1.0};

class Model {
 public:
  // The mass-dependent constants of H, B, G (docs/MODEL.md §2). Each is affine in
  // every link mass, so a time-varying mass is a cheap blend of two of these
  // (see TruePlant) instead of a new Model per evaluation.
  struct Inertial {
    double total_mass = 0.0;
    double mu[5] = {};
    double h_diag[5] = {};
    double coupling[8] = {};  // l_i mu_j for the coupled pairs
    // J N^2 of the rotors (docs/MODEL.md §2): h_diag holds its diagonal share,
    // the kernel adds the constant couplings of adjacent links.
    double rotor = 0.0;
    // this + w * d, member by member
    Inertial plus_scaled(const Inertial& d, double w) const;
  };

  explicit Model(const ModelParams& params);  // throws InvalidModel

  // The constants of `params` without validating them (for derivatives / blends).
  static Inertial inertial_of(const ModelParams& params);
  const Inertial& inertial() const { return k_; }
  // dynamics with other inertial constants (same kinematics and gravity).
  static void dynamics_with(const Inertial& k, double gravity, const Trig& trig, const Vec5& dtheta, Dynamics& out);
  // Two robots at the same state (the nominal model and the true plant), the
  // state's trigonometric products computed once.
  static void dynamics_with(const Inertial& ka, double gravity_a, Dynamics& a, const Inertial& kb, double gravity_b,
                            Dynamics& b, const Trig& trig, const Vec5& dtheta);

  const ModelParams& params() const { return p_; }
  double total_mass() const { return k_.total_mass; }
  // mu_i of docs/MODEL.md §2: the first moment that link i's angle carries.
  double first_moment(int i) const { return k_.mu[i]; }

  // --- dynamics (absolute angles) ---
  void dynamics(const Trig& trig, const Vec5& dtheta, Dynamics& out) const;
  Dynamics dynamics(const Vec5& theta, const Vec5& dtheta) const;
  Mat5 mass_matrix(const Vec5& theta) const;
  Vec5 bias(const Vec5& theta, const Vec5& dtheta) const;  // B: Coriolis/centrifugal
  Vec5 gravity(const Vec5& theta) const;                   // G = dV/dtheta
  // theta_dd = H^-1 (tau - B - G)
  Vec5 forward_dynamics(const Vec5& theta, const Vec5& dtheta, const Vec5& tau_theta) const;

  double kinetic_energy(const Vec5& theta, const Vec5& dtheta) const;
  double potential_energy(const Vec5& theta) const;  // zero at stance-foot height

  // --- kinematics (stance foot at the origin) ---
  // Position of a point is sum_i coef_i * (sin th_i, up_i cos th_i); these are the coef.
  Vec5 point_coefficients(Point p) const;
  // COM of link i (0..4).
  Vec5 link_com_coefficients(int i) const;

  Vec2 position(Point p, const Vec5& theta) const;
  Mat25 jacobian(Point p, const Vec5& theta) const;
  // d/dt(J) * dtheta, so that the point's acceleration is J theta_dd + this.
  Vec2 jacobian_dot_times_velocity(Point p, const Vec5& theta, const Vec5& dtheta) const;

  Vec2 link_com_position(int i, const Vec5& theta) const;
  Mat25 link_com_jacobian(int i, const Vec5& theta) const;

  static Vec2 position_from(const Vec5& coef, const Trig& trig);
  static Mat25 jacobian_from(const Vec5& coef, const Trig& trig);
  static Vec2 jdot_v_from(const Vec5& coef, const Trig& trig, const Vec5& dtheta);

 private:
  ModelParams p_;
  // couplings in k_ are for the pairs (0,1),(0,2),(0,3),(0,4),(1,2),(1,3),(1,4),(3,4)
  Inertial k_;
  double a_[5] = {};  // COM distance from the joint nearer the stance foot
};

}  // namespace biped

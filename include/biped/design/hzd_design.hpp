#pragma once
// Gait design by hybrid zero dynamics, single support (docs/DESIGN.md): the
// Bezier coefficients of the four actuated joints' virtual constraints (the
// phase variable the stance leg's angle, gait/bezier_fit.hpp) that minimise the
// torque cost of the periodic orbit per distance, with the orbit's ground forces,
// torques, swing-foot clearance and impact feasible, solved by IPOPT with exact
// first derivatives (forward-mode AD, numerics/dual.hpp, through the model's
// templated kernels) and a limited-memory (L-BFGS) Hessian.
//
// Unknowns x: the pre-impact configuration q- (5), the free coefficients
// alpha_2 .. alpha_{M-1} (4 each), the pre-impact phase rate s_dot- and a peak-torque
// bound. Impact invariance is a substitution: alpha_M = q-_{1..4}, alpha_0 = (R q-)_{1..4},
// theta_plus = c . R q-, and alpha_1 = alpha_0 + v+_{1..4} / (M r) from the impact's
// post-impact rates v+ (per unit s_dot-) and r = c . v+ / (theta_minus - theta_plus).
#include <string>
#include <vector>

#include "biped/design/zero_dynamics.hpp"
#include "biped/gait/phase_gait.hpp"
#include "biped/model/params.hpp"

namespace biped {

struct DesignSpec {
  ModelParams model = ModelParams::paper();
  double step_length_m = 0.30;
  double speed_mps = 0.0;  // 0: free (the cost decides)
  int degree = 6;          // M, 3..8
  int intervals = 20;      // Simpson intervals of the step; constraints at their ends and middles
  // Cost: weight_torque_sq * int |u|^2 dt / step length + weight_peak_torque * max |u_j|.
  double weight_torque_sq = 1.0, weight_peak_torque = 0.0;
  // Constraints along the orbit.
  double min_normal_force_N = 20.0;
  double mu = 0.5;            // design friction coefficient (below the walk's)
  double clearance_m = 0.03;  // swing foot above clearance (4 s (1 - s))^2 (a profile it lands through)
  Vec4 torque_limit_Nm = Vec4::Constant(150.0);
  Vec4 joint_lower_rad = (Vec4() << 0.05, -3.0, -10.0, 0.05).finished();  // q1..q4 (knees not hyperextended)
  Vec4 joint_upper_rad = (Vec4() << 2.5, 3.0, 10.0, 2.5).finished();
  double max_map_slope = 0.9;   // delta^2 <= this (a stable orbit)
  double min_phase_rate = 0.3;  // s_dot >= this over the step (1/s)
  // The start: a phase gait of this shape at the step length, fitted (gait/bezier_fit.hpp).
  PhaseGaitParams start{};
  // IPOPT.
  int max_iterations = 500;
  double tolerance = 1e-9;
  double max_time_s = 60.0;
  int print_level = 0;
  std::vector<std::string> problems(const std::string& prefix = "design.") const;
};

struct DesignSummary {
  double cost = 0.0;             // the objective
  double torque_sq_per_m = 0.0;  // int |u|^2 dt / step length (N^2 m^2 s / m)
  double peak_torque_Nm = 0.0;
  double step_length_m = 0.0, step_time_s = 0.0, speed_mps = 0.0;
  double cost_of_transport = 0.0;  // int sum |u_j dq_j| dt / (m g step length)
  double min_normal_force_N = 0.0, max_friction_ratio = 0.0;
  double max_violation = 0.0;       // the worst constraint on a grid 8 times finer than the nodes
  std::string max_violation_where;  // its name and phase
  double fine_cost = 0.0;           // the cost on that grid
  ZeroDynamics zd;                  // of the designed gait (fine quadrature)
  double impact_impulse_y_Ns = 0.0, impact_friction_ratio = 0.0, old_foot_lift_mps = 0.0;
};

struct DesignResult {
  bool converged = false;
  std::string status;  // IPOPT's
  std::string worst;   // on failure: the worst violated constraint and where on the step
  int iterations = 0;
  double time_s = 0.0, derivative_time_s = 0.0;
  int evaluations = 0, derivative_evaluations = 0;
  BezierGaitParams gait;
  DesignSummary summary;
};

// Throws std::invalid_argument for a spec with problems or a start the legs cannot follow.
DesignResult design_gait(const DesignSpec& spec);

// The design's cost and constraints of gait x on its grid (for tests: the
// derivatives of the transcription against central differences).
struct DesignProblemProbe {
  std::vector<double> x0;                     // the start
  std::vector<std::string> constraint_names;  // "normal_force at s = 0.250"
  // f and g at x (false where the orbit is not defined: s_dot^2 <= 0).
  bool eval(const std::vector<double>& x, double& f, std::vector<double>& g) const;
  // Their exact gradient and Jacobian (row-major, m x n).
  bool jacobian(const std::vector<double>& x, std::vector<double>& grad, std::vector<double>& jac) const;
  DesignSpec spec;
};
DesignProblemProbe design_probe(const DesignSpec& spec);

}  // namespace biped

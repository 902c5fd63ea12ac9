#pragma once
// One evaluation of a candidate: its parameters set on the tuned controller,
// the controller run on robots 0..robots-1 of the campaign (each the run
// `biped mc` makes of that sample), the constraints checked on every robot and
// each objective reduced over the robots.
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "biped/sim/metrics.hpp"
#include "biped/tune/tune_spec.hpp"

namespace biped::tune {

// What an infeasible candidate costs: kPenalty * (1 + fraction of robots that
// violate a constraint), on every objective: above any feasible cost, and
// lower for candidates closer to feasible, so the search is pulled inwards.
inline constexpr double kPenalty = 1e6;

// One robot's run: its status and metrics (what `biped mc` computes of that sample).
struct RobotRun {
  bool completed = false;
  std::string why;  // the failure or the broken constraint, empty when none
  RunMetrics metrics;
};
// A metric of metrics() for joint 0..3, or -1 for the worst joint (the metric itself for the aggregates).
double metric_value(const RunMetrics& m, const std::string& metric, int joint);

struct Evaluation {
  std::vector<double> x;           // the parameters, in spec order, as set
  std::vector<double> objectives;  // spec order; penalised when infeasible
  bool feasible = false;
  std::uint64_t violating = 0;  // robots that failed or broke a constraint
  std::string why;              // the first violation ("robot 3: contact lost at t = 0.21 s")
  double cost() const { return objectives.front(); }
};

class Evaluator {
 public:
  Evaluator(const TuneProblem& p, unsigned threads);
  // Throws std::invalid_argument when x cannot be set (a value the schema refuses).
  Evaluation evaluate(const std::vector<double>& x, std::vector<RobotRun>* runs = nullptr) const;
  // The scenario of robot k with x set (what best.yaml's campaign reruns).
  Scenario robot_scenario(const std::vector<double>& x, std::uint64_t k) const;
  const TuneProblem& problem() const { return p_; }

 private:
  campaign::Campaign with(const std::vector<double>& x) const;
  const TuneProblem& p_;
  unsigned threads_;
};

// The statistic of values (type-7 percentiles, as campaign summaries).
double reduce(Statistic s, std::vector<double> values);

}  // namespace biped::tune

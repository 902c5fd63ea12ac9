#pragma once
// The metrics a campaign keeps per controller and sample (the columns of
// samples.csv), by the kind of scenario it samples: a single-support step
// (tracking error, torque, ankle drift) or a walk (steps, speed, contact).
#include <string>
#include <vector>

namespace biped::campaign {

enum class MetricSetKind { SingleStep, Walking };

struct MetricInfo {
  std::string name;        // the column after "<controller>." ("max_abs_error[0]", "mean_speed_mps")
  std::string unit;        // the figure's axis label
  bool log_scale = false;  // the figure's y axis
};

struct MetricSet {
  MetricSetKind kind;
  std::vector<MetricInfo> metrics;
  std::vector<std::string> names;  // metrics[i].name
  std::size_t size() const { return metrics.size(); }
};

const MetricSet& metric_set(MetricSetKind kind);
// The set whose first metric is `name` (how a samples.csv header says its kind); nullptr for none.
const MetricSet* metric_set_starting_with(const std::string& name);
// The file stem of a metric's figure: "max_abs_error[0]" -> "max_abs_error_0".
std::string figure_stem(const std::string& metric_name);

}  // namespace biped::campaign

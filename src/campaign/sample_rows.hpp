#pragma once
// What the one-robot and the lane paths of a campaign (sampling.cpp,
// lanes.cpp) share: a sample's empty row and one controller's part of it.
#include <memory>
#include <span>
#include <vector>

#include "biped/campaign/campaign.hpp"
#include "biped/sim/batch.hpp"

namespace biped::campaign::detail {

// A reason as one CSV-safe line (no line break).
inline std::string one_line(std::string s) {
  for (auto& ch : s)
    if (ch == '\n' || ch == '\r') ch = ' ';
  return s;
}

// A row's part of one controller's run (the same for both paths).
inline void controller_row(const BatchRunResult& r, ControllerRow& cr) {
  cr.status = to_string(r.status);
  cr.reason = one_line(r.reason);
  const RunMetrics& m = r.metrics;
  for (int j = 0; j < 4; ++j) {
    cr.metrics[j] = m.max_abs_error[j];
    cr.metrics[4 + j] = m.rms_error[j];
    cr.metrics[8 + j] = m.max_abs_torque[j];
  }
  cr.metrics[12] = m.ankle_drift;
  for (int j = 0; j < 4; ++j) cr.metrics[13 + j] = m.chattering[j];
  cr.metrics[17] = m.energy_J;
  cr.contact_valid = m.contact_valid;
}

inline SampleRow empty_row(const Campaign& c, std::uint64_t index) {
  SampleRow row;
  row.index = index;
  row.controllers.resize(c.controllers.size());
  for (auto& cr : row.controllers) cr.metrics.assign(c.metrics().size(), 0.0);
  return row;
}

// Runs up to batch_width() samples (positions `index`) in lanes into rows: a
// sample that is not a valid scenario gets run_sample's row (lanes.cpp).
void samples_in_lanes(const Campaign& c, std::span<const std::uint64_t> index, ReferenceCache& cache,
                      LaneShared& shared, std::span<SampleRow> rows);

}  // namespace biped::campaign::detail

#pragma once
// What every lane of simulate_batch() must equal: simulate()'s run of its
// robot, bit for bit (status, reason, end time, steps, every metric). Shared by
// tests/test_batch.cpp and the suite over every registered kind
// (tests/test_every_controller.cpp).
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <string>
#include <tuple>

#include "biped/sim/batch.hpp"

namespace biped::test_support {

inline std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

inline void expect_same_bits(const Vec4& a, const Vec4& b, const char* name) {
  for (int j = 0; j < 4; ++j) EXPECT_EQ(bits(a[j]), bits(b[j])) << name << "[" << j << "]";
}

// Everything a lane reports: status, reason, end time, steps and every metric, bit for bit.
inline void expect_same(const BatchRunResult& scalar, const BatchRunResult& lane, const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_EQ(scalar.status, lane.status);
  EXPECT_EQ(scalar.reason, lane.reason);
  EXPECT_EQ(bits(scalar.end_time_s), bits(lane.end_time_s));
  EXPECT_EQ(scalar.steps, lane.steps);
  const RunMetrics &a = scalar.metrics, &b = lane.metrics;
  expect_same_bits(a.max_abs_error, b.max_abs_error, "max_abs_error");
  expect_same_bits(a.rms_error, b.rms_error, "rms_error");
  expect_same_bits(a.final_abs_error, b.final_abs_error, "final_abs_error");
  expect_same_bits(a.max_abs_torque, b.max_abs_torque, "max_abs_torque");
  expect_same_bits(a.chattering, b.chattering, "chattering");
  expect_same_bits(a.observer_correlation, b.observer_correlation, "observer_correlation");
  expect_same_bits(a.observer_explained, b.observer_explained, "observer_explained");
  expect_same_bits(a.max_abs_upsilon, b.max_abs_upsilon, "max_abs_upsilon");
  expect_same_bits(a.time_saturated, b.time_saturated, "time_saturated");
  for (const auto& [name, x, y] :
       {std::tuple{"ise", a.ise, b.ise},
        {"itae", a.itae, b.itae},
        {"energy_J", a.energy_J, b.energy_J},
        {"ankle_drift", a.ankle_drift, b.ankle_drift},
        {"final_ankle_drift", a.final_ankle_drift, b.final_ankle_drift},
        {"min_normal_force", a.min_normal_force, b.min_normal_force},
        {"max_friction_ratio", a.max_friction_ratio, b.max_friction_ratio},
        {"time_normal_violated", a.time_normal_violated, b.time_normal_violated},
        {"time_friction_violated", a.time_friction_violated, b.time_friction_violated},
        {"first_contact_violation_t", a.first_contact_violation_t, b.first_contact_violation_t},
        {"min_swing_foot_height", a.min_swing_foot_height, b.min_swing_foot_height}})
    EXPECT_EQ(bits(x), bits(y)) << name;
  EXPECT_EQ(a.contact_valid, b.contact_valid);
  EXPECT_EQ(a.swing_foot_clear, b.swing_foot_clear);
}

}  // namespace biped::test_support

#pragma once
// Helpers shared by the verification tests (model, relative, plant, gait, CLI):
// residual reporting, seeded random vectors, the paper's model, and checking
// an exception's type and message, the single-support scenario files of a folder.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>
#include <yaml-cpp/yaml.h>

#include "biped/model/model.hpp"

namespace biped::test_support {

inline constexpr double kPi = std::numbers::pi;

// Prints "[ residual ] <test>: key = value" and records it as a test property:
// every tolerance in the suite sits ~10x above the residual it reports.
inline void report(const std::string& key, double value) {
  std::ostringstream os;
  os << std::scientific << std::setprecision(3) << value;
  ::testing::Test::RecordProperty(key, os.str());
  std::cout << "[ residual ] " << ::testing::UnitTest::GetInstance()->current_test_info()->name() << ": " << key
            << " = " << os.str() << "\n";
}

// N values uniform in [lo, hi) from `rng` (default: a 5-vector).
template <int N = 5>
Eigen::Matrix<double, N, 1> uniform_vec(std::mt19937& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = u(rng);
  return v;
}

inline double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

// A double-support posture near the paper's step: the rear (stance) leg leaning
// forward from the origin, the front (swing) leg reaching forward from the hip,
// both feet near the ground (absolute angles).
inline Vec5 ds_posture(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.08, 0.08);
  Vec5 th;
  th << 0.25 + u(rng), 0.15 + u(rng), 0.05 + u(rng), 0.35 + u(rng), 0.25 + u(rng);
  return th;
}

// Five independent normals of standard deviation sigma (rates in rad/s, torques in N m).
inline Vec5 random_normals(std::mt19937& rng, double sigma) {
  std::normal_distribution<double> n(0.0, sigma);
  Vec5 v;
  for (int i = 0; i < 5; ++i) v[i] = n(rng);
  return v;
}

inline const Model& paper_model() {
  static const Model m(ModelParams::paper());
  return m;
}

// Expect `f` to throw E with every string of `needles` in its message.
template <typename E>
void expect_throw_with(const std::function<void()>& f, std::initializer_list<std::string> needles) {
  try {
    f();
    ADD_FAILURE() << "expected an exception";
  } catch (const E& e) {
    const std::string msg = e.what();
    for (const auto& n : needles) EXPECT_NE(msg.find(n), std::string::npos) << "'" << n << "' not in: " << msg;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
}

// The *.yaml files of `dir` that are single-support scenarios, sorted: scenarios/
// also holds walking scenarios (`walk:`) and Monte Carlo campaigns (`campaign:`),
// read by their own loaders. A file that is not valid YAML counts as a scenario
// (the loader's tests want to see it fail).
inline std::vector<std::filesystem::path> scenario_files(const std::filesystem::path& dir) {
  auto other_kind = [](const std::filesystem::path& p) {
    try {
      const YAML::Node n = YAML::LoadFile(p.string());
      return n.IsMap() && (n["walk"] || n["campaign"] || n["tune"]);
    } catch (const YAML::Exception&) {
      return false;
    }
  };
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".yaml" && !other_kind(e.path())) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace biped::test_support

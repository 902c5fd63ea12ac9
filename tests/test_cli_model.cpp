// End-to-end checks of `biped model` and `biped gait`: run the CLI, parse its
// JSON, compare with the library. JSON doubles round-trip, so the numbers must
// agree to the last bit (checked at 1e-15 relative).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>

#include "biped/gait/clock_gait.hpp"
#include "biped/model/model.hpp"
#include "biped/model/relative.hpp"
#include "biped/plant/true_plant.hpp"

#include "cli_support.hpp"
#include "support.hpp"

namespace biped {
namespace {

using namespace test_support;

using nlohmann::json;

using Args = std::vector<std::string>;

struct RunResult {
  int exit_code = -1;
  std::string out;
};

// Run `biped <args>` and capture stdout (and stderr after it when merge_stderr).
RunResult cli(const Args& args, bool merge_stderr = false) {
  const CliResult r = run_cli(args);
  return {r.code, merge_stderr ? r.out + r.err : r.out};
}

std::string csv(const Vec5& v) {
  std::string s;
  for (int i = 0; i < 5; ++i) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v[i]);
    s += (i ? "," : "") + std::string(b);
  }
  return s;
}

// max |json - expected| / max(1, max|expected|) over a vector or a matrix.
template <typename Derived>
double rel_diff(const json& j, const Eigen::MatrixBase<Derived>& m) {
  double scale = 1.0, diff = 0.0;
  if (m.cols() == 1) {
    EXPECT_TRUE(j.is_array());
    EXPECT_EQ(j.size(), static_cast<std::size_t>(m.rows()));
    if (!j.is_array() || j.size() != static_cast<std::size_t>(m.rows())) return 1e300;
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      scale = std::max(scale, std::abs(m(i, 0)));
      diff = std::max(diff, std::abs(j[i].get<double>() - m(i, 0)));
    }
  } else {
    EXPECT_EQ(j.size(), static_cast<std::size_t>(m.rows()));
    if (j.size() != static_cast<std::size_t>(m.rows())) return 1e300;
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
      EXPECT_EQ(j[r].size(), static_cast<std::size_t>(m.cols()));
      if (j[r].size() != static_cast<std::size_t>(m.cols())) return 1e300;
      for (Eigen::Index c = 0; c < m.cols(); ++c) {
        scale = std::max(scale, std::abs(m(r, c)));
        diff = std::max(diff, std::abs(j[r][c].get<double>() - m(r, c)));
      }
    }
  }
  return diff / scale;
}

TEST(Cli, ModelPrintsTheLibraryValues) {
  const Model model(ModelParams::paper());
  std::mt19937 rng(77u);
  std::uniform_real_distribution<double> ua(-3.14159, 3.14159), uv(-3.0, 3.0);
  double worst = 0.0, worst_H = 0.0;
  for (int n = 0; n < 3; ++n) {
    Vec5 th, dth;
    for (int i = 0; i < 5; ++i) th[i] = ua(rng);
    for (int i = 0; i < 5; ++i) dth[i] = uv(rng);
    const RunResult r = cli({"model", "--theta", csv(th), "--dtheta", csv(dth)});
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const json j = json::parse(r.out);
    for (const char* key : {"theta", "dtheta", "H", "B", "G", "relative", "hip", "swing_foot", "energy"})
      ASSERT_TRUE(j.contains(key)) << key;
    for (const char* key : {"q", "dq", "H", "B", "G"}) ASSERT_TRUE(j["relative"].contains(key)) << key;
    ASSERT_TRUE(j["energy"].contains("kinetic"));
    ASSERT_TRUE(j["energy"].contains("potential"));
    ASSERT_EQ(j["H"].size(), 5u);
    for (const auto& row : j["H"]) ASSERT_EQ(row.size(), 5u);

    const Dynamics d = model.dynamics(th, dth);
    RelativeDynamics rd;
    to_relative(d, rd);
    const double eH = rel_diff(j["H"], d.H);
    worst_H = std::max(worst_H, eH);
    double e = 0.0;
    e = std::max(e, rel_diff(j["theta"], th));
    e = std::max(e, rel_diff(j["dtheta"], dth));
    e = std::max(e, rel_diff(j["B"], d.B));
    e = std::max(e, rel_diff(j["G"], d.G));
    e = std::max(e, rel_diff(j["relative"]["q"], to_relative(th)));
    e = std::max(e, rel_diff(j["relative"]["dq"], to_relative(dth)));
    e = std::max(e, rel_diff(j["relative"]["H"], rd.H));
    e = std::max(e, rel_diff(j["relative"]["B"], rd.B));
    e = std::max(e, rel_diff(j["relative"]["G"], rd.G));
    e = std::max(e, rel_diff(j["hip"], model.position(Point::Hip, th)));
    e = std::max(e, rel_diff(j["swing_foot"], model.position(Point::SwingFoot, th)));
    const double K = model.kinetic_energy(th, dth), V = model.potential_energy(th);
    e = std::max(e, std::abs(j["energy"]["kinetic"].get<double>() - K) / std::max(1.0, std::abs(K)));
    e = std::max(e, std::abs(j["energy"]["potential"].get<double>() - V) / std::max(1.0, std::abs(V)));
    worst = std::max(worst, e);
  }
  report("max |H_cli - H_lib| / max|H|", worst_H);
  report("max relative difference of the other fields", worst);
  EXPECT_LE(worst_H, 1e-15);
  EXPECT_LE(worst, 1e-15);
}

TEST(Cli, ModelTruePlantUsesTheUncertainModel) {
  Vec5 th;
  th << 0.1, -0.2, 0.05, 0.3, -0.1;
  const RunResult r = cli({"model", "--plant", "true", "--t", "0.15", "--theta", csv(th)});
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const json j = json::parse(r.out);
  const Model truth = TruePlant(ModelParams::paper(), UncertaintyLaw::paper()).model_at(0.15);
  const double e = rel_diff(j["H"], truth.mass_matrix(th));
  report("max |H_cli(true, t=0.15) - H_lib| / max|H|", e);
  EXPECT_LE(e, 1e-15);
  // and it really differs from the nominal one
  EXPECT_GT(rel_diff(j["H"], Model(ModelParams::paper()).mass_matrix(th)), 0.1);
}

// H printed equals the library's to the bit (JSON doubles round-trip).
void expect_h_bits(const json& H, const Mat5& want) {
  ASSERT_EQ(H.size(), 5u);
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 5; ++c) EXPECT_EQ(H[r][c].get<double>(), want(r, c)) << r << "," << c;
}

// --model names a preset and --set changes it, through the scenario loader's model: reader.
TEST(Cli, ModelTakesAPresetAndModelKeys) {
  Vec5 th, dth;
  th << 0.1, -0.2, 0.05, 0.3, -0.1;
  dth << 0.3, -0.5, 0.2, 1.0, -0.7;
  RunResult r = cli({"model", "--model", "rabbit_book", "--theta", csv(th), "--dtheta", csv(dth)});
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const Model book(ModelParams::rabbit_book());
  json j = json::parse(r.out);
  expect_h_bits(j["H"], book.mass_matrix(th));
  EXPECT_EQ(j["energy"]["kinetic"].get<double>(), book.kinetic_energy(th, dth));
  EXPECT_EQ(j["swing_foot"][1].get<double>(), book.position(Point::SwingFoot, th)[1]);
  r = cli({"model", "--model", "rabbit", "--theta", csv(th)});
  ASSERT_EQ(r.exit_code, 0) << r.out;
  expect_h_bits(json::parse(r.out)["H"], Model(ModelParams::rabbit()).mass_matrix(th));
  // FROST's motors: J N^2 = 0.83 kg m^2 on each actuated joint.
  r = cli({"model", "--model", "rabbit_book", "--set", "model.rotor.inertia_kgm2=3.32e-4", "--set",
           "model.rotor.gear_ratio=50", "--theta", csv(th)});
  ASSERT_EQ(r.exit_code, 0) << r.out;
  ModelParams geared = ModelParams::rabbit_book();
  geared.rotor = {3.32e-4, 50.0};
  j = json::parse(r.out);
  expect_h_bits(j["H"], Model(geared).mass_matrix(th));
  EXPECT_NEAR(j["relative"]["H"][1][1].get<double>() - relative_dynamics(book, to_relative(th), Vec5::Zero()).H(1, 1),
              0.83, 1e-12);
  // The true plant on that robot.
  r = cli({"model", "--model", "rabbit_book", "--plant", "true", "--t", "0.2", "--theta", csv(th)});
  ASSERT_EQ(r.exit_code, 0) << r.out;
  expect_h_bits(json::parse(r.out)["H"],
                TruePlant(ModelParams::rabbit_book(), UncertaintyLaw::paper()).model_at(0.2).mass_matrix(th));
  // Without --model: the paper's robot, as before.
  r = cli({"model", "--theta", csv(th)});
  ASSERT_EQ(r.exit_code, 0) << r.out;
  expect_h_bits(json::parse(r.out)["H"], Model(ModelParams::paper()).mass_matrix(th));
}

TEST(Cli, ModelKeysThatAreWrongAreNamed) {
  const std::pair<Args, std::string> cases[] = {
      {{"--set", "model.rotor.gear_ratio=0"}, "model.rotor.gear_ratio: must lie in (0, 1000], got 0"},
      {{"--set", "model.rotor.inertia_kgm2=-1"}, "model.rotor.inertia_kgm2: must lie in [0, 1], got -1"},
      {{"--set", "model.rotor.inertia_kgm2=.nan"}, "model.rotor.inertia_kgm2"},
      {{"--set", "model.rotor.inertia=1"}, "model.rotor.inertia"},
      {{"--set", "sim.dt_s=0.1"}, "'sim.dt_s': not a model key"},
      {{"--set", "model.links.torso.mass_kg"}, "must be path=value"},
      {{"--model", "robbit"}, "--model"},
  };
  for (const auto& [extra, needle] : cases) {
    Args args{"model", "--theta", "0,0,0,0,0"};
    args.insert(args.end(), extra.begin(), extra.end());
    const RunResult r = cli(args, true);
    EXPECT_EQ(r.exit_code, 2) << needle << ": " << r.out;
    EXPECT_NE(r.out.find(needle), std::string::npos) << r.out;
  }
}

TEST(Cli, GaitPrintsQDqDdq) {
  const RunResult r = cli({"gait", "--t", "0.3"});
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const json j = json::parse(r.out);
  for (const char* key : {"q", "dq", "ddq"}) {
    ASSERT_TRUE(j.contains(key)) << key;
    ASSERT_EQ(j[key].size(), 5u) << key;
  }
  const GaitSample g = ClockGait(GaitParams{}, ModelParams::paper()).at(0.3);
  const double e = std::max({rel_diff(j["q"], g.q), rel_diff(j["dq"], g.dq), rel_diff(j["ddq"], g.ddq)});
  report("max relative |gait_cli - gait_lib|", e);
  EXPECT_LE(e, 1e-15);
}

TEST(Cli, BadInputExitsWithCode2) {
  {
    const RunResult r = cli({"model", "--theta", "1,2"}, true);
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_NE(r.out.find("--theta"), std::string::npos) << r.out;
  }
  {
    const RunResult r = cli({"model", "--theta", "1,2,x,4,5"}, true);
    EXPECT_EQ(r.exit_code, 2) << r.out;
  }
  {
    const RunResult r = cli({"model", "--theta", "0,0,0,0,0", "--dtheta", "1,2,3"}, true);
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_NE(r.out.find("--dtheta"), std::string::npos) << r.out;
  }
  {
    const RunResult r = cli({"model"}, true);  // --theta is required
    EXPECT_EQ(r.exit_code, 2) << r.out;
  }
  {
    const RunResult r = cli({"gait", "--t", "0.3", "--hip-height", "0.7"}, true);  // unreachable
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_NE(r.out.find("hip_height_m"), std::string::npos) << r.out;
  }
  {
    // A time whose torso phase overflows names --t (it printed "mass_kg ... -nan").
    const RunResult r = cli({"model", "--theta", "0,0,0,0,0", "--plant", "true", "--t", "1e308"}, true);
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_NE(r.out.find("--t: must lie in [-1e9, 1e9] s, got 1e+308"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
  }
  {
    const RunResult r = cli({"model", "--theta", "0,0,0,0,0"}, true);  // sanity: good input is accepted
    EXPECT_EQ(r.exit_code, 0) << r.out;
  }
}

TEST(Cli, GaitTimeOutsideTheStepIsBadInput) {
  // Beyond the period the legs cannot reach: the reference was printed as nulls with exit 0.
  for (const char* t : {"0.7", "-0.01", "nan", "inf"}) {
    const RunResult r = cli({"gait", "--t", t}, true);
    EXPECT_EQ(r.exit_code, 2) << t << ": " << r.out;
    EXPECT_NE(r.out.find(std::string("--t: must lie within the step, 0 <= t <= 0.6 s (--period), got ")),
              std::string::npos)
        << r.out;
    EXPECT_EQ(r.out.find("null"), std::string::npos) << r.out;
  }
  const RunResult p = cli({"gait", "--t", "0.9", "--period", "0.8"}, true);
  EXPECT_NE(p.out.find("0 <= t <= 0.8 s (--period), got 0.9"), std::string::npos) << p.out;
  // The ends of the step are in range.
  for (const char* t : {"0", "0.6"}) EXPECT_EQ(cli({"gait", "--t", t}).exit_code, 0) << t;
}

TEST(Cli, ModelNeverPrintsNulls) {
  for (const Args& args :
       {Args{"model", "--theta", "0,0,0,0,0", "--dtheta", "1e200,0,0,0,0"},
        Args{"model", "--theta", "0,0,0,0,0", "--dtheta", "nan,0,0,0,0"}, Args{"model", "--theta", "0,0,0,0,inf"},
        Args{"model", "--theta", "0,0,0,0,0", "--t", "nan"}, Args{"model", "--theta", "0,0,0,0,0,0"}}) {
    const RunResult r = cli(args, true);
    EXPECT_EQ(r.exit_code, 2) << args.back() << ": " << r.out;
    EXPECT_EQ(r.out.find("null"), std::string::npos) << r.out;
  }
  const RunResult big = cli({"model", "--theta", "0,0,0,0,0", "--dtheta", "1e200,0,0,0,0"}, true);
  EXPECT_NE(big.out.find("--dtheta: the velocity terms overflow"), std::string::npos) << big.out;
}

}  // namespace
}  // namespace biped

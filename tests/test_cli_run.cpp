// `biped run` and `biped validate` end to end: exit codes, outputs, nothing
// simulated on bad input, a failed run still writes what it recorded.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <fstream>
#include <nlohmann/json.hpp>

#include "biped/scenario/scenario_yaml.hpp"

#include "cli_support.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using namespace biped;
using namespace biped::test_support;

namespace {

const fs::path kSource = BIPED_SOURCE_DIR;
const std::string kCli = BIPED_CLI;

using Result = CliResult;
using Args = std::vector<std::string>;

class CliRun : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    tmp_ = fs::temp_directory_path() / fmt_name(info->name());
    fs::remove_all(tmp_);
    fs::create_directories(tmp_);
  }
  void TearDown() override { fs::remove_all(tmp_); }
  static std::string fmt_name(const std::string& test) {
    return "biped_cli_" + test + "_" + std::to_string(::getpid());
  }

  // Runs the CLI in tmp_ (so default output dirs land there).
  Result cli(const Args& args) { return run_cli(args, in_folder(tmp_)); }
  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = tmp_ / name;
    std::ofstream(p) << text;
    return p;
  }

  fs::path tmp_;
};

}  // namespace

TEST_F(CliRun, ValidateAcceptsEveryShippedScenario) {
  Args args{"validate"};
  const auto files = scenario_files(kSource / "scenarios");
  for (const auto& f : files) args.push_back(f.string());
  const Result r = cli(args);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  for (const auto& f : files) EXPECT_NE(r.out.find(f.string() + ": ok"), std::string::npos) << r.out;
}

TEST_F(CliRun, EveryShippedScenarioRuns) {
  for (const auto& f : scenario_files(kSource / "scenarios")) {
    SCOPED_TRACE(f.string());
    const fs::path out = tmp_ / f.stem();
    const Result r = cli({"run", f.string(), "--no-plots", "--out", out.string()});
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_TRUE(fs::exists(out / "summary.json"));
    EXPECT_TRUE(fs::exists(out / "scenario.resolved.yaml"));
    const Scenario sc = io::load_scenario_file(f);
    for (const auto& c : sc.controllers) {
      EXPECT_TRUE(fs::exists(out / (c.name + ".csv"))) << c.name;
      EXPECT_NE(r.out.find(c.name + ": completed"), std::string::npos) << r.out;
    }
    EXPECT_NE(r.out.find("contact: "), std::string::npos) << r.out;
  }
}

TEST_F(CliRun, MalformedFilesExit2AndSimulateNothing) {
  const auto files = scenario_files(kSource / "tests/malformed");
  ASSERT_GE(files.size(), 15u);
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    const Result v = cli({"validate", f.string()});
    EXPECT_EQ(v.code, 2) << v.out << v.err;
    EXPECT_NE(v.err.find("invalid scenario"), std::string::npos) << v.err;
    const Result r = cli({"run", f.string(), "--no-plots"});
    EXPECT_EQ(r.code, 2) << r.out << r.err;
    EXPECT_NE(r.err.find("invalid scenario"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(tmp_ / "out")) << "output written for an invalid scenario";
  }
}

TEST_F(CliRun, ValidateReportsEachFileAndFailsIfAnyIsInvalid) {
  const Result r = cli({"validate", (kSource / "scenarios/paper.yaml").string(),
                        (kSource / "tests/malformed/negative_mass.yaml").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("paper.yaml: ok"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("model.links.torso.mass_kg: must lie in (0, 1000], got -14.79"), std::string::npos) << r.err;
}

TEST_F(CliRun, RunWritesOutputsAndTheResolvedScenarioReproducesIt) {
  const Result r = cli({"run", (kSource / "scenarios/paper.yaml").string(), "--no-plots", "--set", "sim.mode=sampled",
                        "--set", "controllers[2].smc.phi=0.05"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const fs::path dir = tmp_ / "out/paper";  // default: out/<scenario name>
  for (const char* f : {"summary.json", "scenario.resolved.yaml", "ctc.csv", "smc.csv", "hybrid_smc.csv"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  EXPECT_NE(r.out.find("Table 2"), std::string::npos) << r.out;

  const auto summary = nlohmann::json::parse(slurp(dir / "summary.json"));
  EXPECT_EQ(summary["mode"], "sampled");
  EXPECT_EQ(summary["scenario_file"], (kSource / "scenarios/paper.yaml").string());
  EXPECT_EQ(summary["overrides"].size(), 2u);
  EXPECT_EQ(summary["wnn_seeds"]["hybrid_smc"], 1);

  const Scenario resolved = io::load_scenario_file(dir / "scenario.resolved.yaml");
  const Scenario direct =
      io::load_scenario_file(kSource / "scenarios/paper.yaml", {"sim.mode=sampled", "controllers[2].smc.phi=0.05"});
  EXPECT_EQ(io::scenario_to_yaml_text(resolved), io::scenario_to_yaml_text(direct));
  EXPECT_EQ(resolved.controllers[2].params_as<SmcParams>().phi, 0.05);

  // Running the resolved file gives the same numbers, bit for bit.
  const Result r2 =
      cli({"run", (dir / "scenario.resolved.yaml").string(), "--no-plots", "--out", (tmp_ / "again").string()});
  ASSERT_EQ(r2.code, 0) << r2.err;
  for (const char* f : {"ctc.csv", "smc.csv", "hybrid_smc.csv"})
    EXPECT_EQ(slurp(dir / f), slurp(tmp_ / "again" / f)) << f;
}

TEST_F(CliRun, JsonOutputIsTheSummary) {
  const Result r =
      cli({"run", (kSource / "scenarios/no_uncertainty.yaml").string(), "--no-plots", "--json", "--out", "o"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["scenario"], "no_uncertainty");
  EXPECT_TRUE(j["all_completed"].get<bool>());
  EXPECT_TRUE(j.contains("wnn_seeds"));
}

TEST_F(CliRun, BadOverridesExit2AndWriteNothing) {
  for (const std::string set :
       {"sim.dt_s", "sim.dt_s=-1", "sim.dtt_s=0.1", "controllers[7].kind=ctc", "sim.mode=[1,2"}) {
    const Result r = cli({"run", (kSource / "scenarios/paper.yaml").string(), "--no-plots", "--set", set});
    EXPECT_EQ(r.code, 2) << set << ": " << r.out << r.err;
    EXPECT_FALSE(r.err.empty()) << set;
    EXPECT_FALSE(fs::exists(tmp_ / "out")) << set;
  }
  const Result r = cli({"run", (kSource / "scenarios/paper.yaml").string(), "--no-plots", "--set", "sim.dt_s=-1"});
  EXPECT_NE(r.err.find("sim.dt_s: must be > 0, got -1"), std::string::npos) << r.err;
}

TEST_F(CliRun, RunThatFailsMidwayExits1WithItsCsv) {
  // 1 N m actuators: the robot cannot hold itself up and falls or leaves its joint range.
  const fs::path f = write("weak.yaml", R"(
name: weak
sim:
  torque_limit: 1
controllers:
  - {name: ctc, kind: ctc}
)");
  const Result r = cli({"run", f.string(), "--no-plots", "--out", "run"});
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  const fs::path csv = tmp_ / "run/ctc.csv";
  ASSERT_TRUE(fs::exists(csv));
  const std::string text = slurp(csv);
  EXPECT_GT(std::count(text.begin(), text.end(), '\n'), 2);
  const auto summary = nlohmann::json::parse(slurp(tmp_ / "run/summary.json"));
  EXPECT_FALSE(summary["all_completed"].get<bool>());
  EXPECT_NE(summary["controllers"]["ctc"]["status"], "completed");
  EXPECT_LT(summary["controllers"]["ctc"]["end_time_s"].get<double>(), 0.6);
  EXPECT_TRUE(fs::exists(tmp_ / "run/scenario.resolved.yaml"));
}

TEST_F(CliRun, TinyJointRangeEndsTheRunEarly) {
  const Result r = cli({"run", (kSource / "scenarios/initial_error.yaml").string(), "--no-plots", "--out", "run",
                        "--set", "sim.joint_limits.upper[2]=0.01", "--set", "sim.joint_limits.lower[2]=-0.01"});
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("joint"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(tmp_ / "run/ctc.csv"));
}

// ------------------------------------------------------------------ walk and animate

TEST_F(CliRun, WalkRejectsOptionValuesItWouldIgnore) {
  const std::string walk = (kSource / "scenarios/walk.yaml").string();
  const struct {
    std::vector<std::string> args;
    std::string message;
  } cases[] = {
      {{"--steps", "0"}, "--steps: must be >= 1, got 0"},
      {{"--steps", "-3"}, "--steps: must be >= 1, got -3"},
      {{"--compare-blend", "0", "--out", "o"}, "--compare-blend: must be a phase length in (0, 1]"},
      {{"--compare-blend", "nan", "--out", "o"}, "got nan"},
      {{"--compare-blend", "1.5", "--out", "o"}, "got 1.5"},
      {{"--compare-blend", "0.4"}, "--compare-blend needs --out DIR"},
      {{"--post-impact-blend", "-0.1"}, "--post-impact-blend: must be a phase length in [0, 1] (0 = off), got -0.1"},
  };
  for (const auto& c : cases) {
    Args args{"walk", walk};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const Result r = cli(args);
    EXPECT_EQ(r.code, 2) << c.args[1] << ": " << r.out << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "") << "something ran";
    EXPECT_FALSE(fs::exists(tmp_ / "o"));
  }
  // The edges of the ranges are accepted.
  EXPECT_EQ(cli({"walk", walk, "--steps", "1", "--quiet"}).code, 0);
  EXPECT_EQ(cli({"walk", walk, "--steps", "2", "--quiet", "--compare-blend", "1", "--out", "o"}).code, 0);
}

class CliAnimate : public CliRun {
 protected:
  // run.csv of a real 2-step walk, as lines.
  std::vector<std::string> walk_csv() {
    const Result r = cli({"walk", (kSource / "scenarios/walk.yaml").string(), "--steps", "2", "--quiet", "--out", "w"});
    EXPECT_EQ(r.code, 0) << r.err;
    return lines_of(slurp(tmp_ / "w/run.csv"));
  }
  // animate on a run.csv made of `lines`; its exit code and stderr.
  Result animate(const std::vector<std::string>& lines) {
    fs::create_directories(tmp_ / "a");
    std::ofstream f(tmp_ / "a/run.csv");
    for (const auto& l : lines) f << l << "\n";
    f.close();
    return cli({"animate", "a"});
  }
  static std::string with_cell(std::string line, std::size_t index, const std::string& value) {
    auto cells = split(line);
    cells[index] = value;
    std::string s;
    for (std::size_t i = 0; i < cells.size(); ++i) s += (i ? "," : "") + cells[i];
    return s;
  }
  static std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> v;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) v.push_back(c);
    return v;
  }
  static std::size_t column(const std::string& header, const std::string& name) {
    const auto cols = split(header);
    return static_cast<std::size_t>(std::find(cols.begin(), cols.end(), name) - cols.begin());
  }
};

TEST_F(CliAnimate, BadRunCsvIsNamedNotACrash) {
  const auto csv = walk_csv();
  ASSERT_GT(csv.size(), 10u);
  const std::string& header = csv[0];
  auto rows = [&](std::size_t n) { return std::vector<std::string>(csv.begin(), csv.begin() + static_cast<long>(n)); };
  auto first_t = [&](const std::string& v) {
    auto l = rows(6);
    l[1] = with_cell(l[1], 0, v);
    return l;
  };
  auto drop_column = [&](const std::string& name) {
    auto l = rows(6);
    const std::size_t c = column(header, name);
    for (auto& line : l) {
      auto cells = split(line);
      cells.erase(cells.begin() + static_cast<long>(c));
      line.clear();
      for (std::size_t i = 0; i < cells.size(); ++i) line += (i ? "," : "") + cells[i];
    }
    return l;
  };
  auto hip_nan = rows(6);
  hip_nan[3] = with_cell(hip_nan[3], column(header, "hip_x"), "nan");
  auto back_in_time = rows(6);
  back_in_time[4] = with_cell(back_in_time[4], 0, "-1");
  auto truncated = rows(6);
  truncated[5] = truncated[5].substr(0, 20);
  const struct {
    const char* what;
    std::vector<std::string> lines;
    std::string message;
  } cases[] = {
      {"NaN first t (was a segfault)", first_t("nan"), "a/run.csv:2: column 't' must be a finite number, got 'nan'"},
      {"infinite t", first_t("inf"), "a/run.csv:2: column 't' must be a finite number, got 'inf'"},
      {"t not a number", first_t("x"), "a/run.csv:2: column 't' must be a finite number, got 'x'"},
      {"NaN hip", hip_nan, "a/run.csv:4: column 'hip_x' must be a finite number, got 'nan'"},
      {"t going back", back_in_time, "a/run.csv:5: column 't' goes back in time: -1 after"},
      {"truncated row", truncated, "a/run.csv:6:"},
      {"header only", rows(1), "a/run.csv: no samples"},
      {"empty file", {}, "a/run.csv: empty file"},
      {"no swing_foot_y (was std::out_of_range)", drop_column("swing_foot_y"),
       "a/run.csv: missing column 'swing_foot_y'"},
  };
  for (const auto& c : cases) {
    const Result r = animate(c.lines);
    EXPECT_EQ(r.code, 2) << c.what << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.what << ": " << r.err;
    EXPECT_EQ(lines_of(r.err).size(), 1u) << c.what << ": " << r.err;
  }
  // One sample, and an impact's repeated time, are fine.
  EXPECT_EQ(animate(rows(2)).code, 0);
  auto repeated = rows(6);
  repeated[3] = with_cell(repeated[3], 0, split(repeated[2])[0]);
  EXPECT_EQ(animate(repeated).code, 0);
}

TEST_F(CliAnimate, OptionsNameTheirValue) {
  walk_csv();
  EXPECT_NE(cli({"animate", "w", "--fps", "0"}).err.find("--fps: must be a finite number > 0, got 0"),
            std::string::npos);
  EXPECT_NE(cli({"animate", "w", "--fps", "inf"}).err.find("--fps: must be a finite number > 0, got inf"),
            std::string::npos);
  EXPECT_NE(cli({"animate", "w", "--max-frames", "0"}).err.find("--max-frames: must be >= 1, got 0"),
            std::string::npos);
}

// The paper's figures in its form (src/scenario/paper_figures.cpp): Fig. 4 (stick
// diagram), Figs. 6-7 (sum of |e| on a linear axis) and the learning curve of a
// repeated-step run. Each is drawn, and the numbers in its data file are the
// run's: the sums of the CSV's per-joint errors, the model's kinematics at the
// reference, summary.json's per-trial metrics.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "biped/model/model.hpp"
#include "biped/model/relative.hpp"
#include "biped/scenario/figures.hpp"

#include "cli_support.hpp"

namespace fs = std::filesystem;
using biped::test_support::run_cli;
using biped::test_support::slurp;

namespace {

using Rows = std::vector<std::vector<double>>;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  std::string x;
  while (std::getline(ss, x, ',')) f.push_back(x);
  return f;
}

double number(const std::string& s) { return s == "NaN" ? std::nan("") : std::stod(s); }

// A figure's data file: its blocks (separated by two blank lines), each a
// header line of column names after the '#' comments, then rows of numbers.
struct Block {
  std::string controller;  // from the block's "# index k: controller NAME" comment
  std::vector<std::string> names;
  Rows rows;
  int col(const std::string& n) const {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == n) return static_cast<int>(i);
    ADD_FAILURE() << "no column " << n;
    return 0;
  }
};

std::vector<Block> read_blocks(const fs::path& p) {
  std::ifstream in(p);
  std::vector<Block> blocks(1);
  std::string line;
  int blank = 0;
  while (std::getline(in, line)) {
    if (line.empty()) {
      if (++blank == 2) blocks.emplace_back();
      continue;
    }
    blank = 0;
    if (line[0] == '#') {
      if (const auto p = line.find(": controller "); p != std::string::npos)
        blocks.back().controller = line.substr(p + 13);
      continue;
    }
    auto f = split(line);
    if (blocks.back().names.empty()) {
      blocks.back().names = f;
      continue;
    }
    std::vector<double> r;
    for (const auto& x : f) r.push_back(number(x));
    blocks.back().rows.push_back(r);
  }
  return blocks;
}

// A controller's CSV as named columns.
std::map<std::string, std::vector<double>> read_csv(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  const auto names = split(line);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    const auto f = split(line);
    for (std::size_t i = 0; i < f.size(); ++i) cols[names[i]].push_back(number(f[i]));
  }
  return cols;
}

fs::path temp_dir(const std::string& tag) {
  const fs::path d = fs::temp_directory_path() / ("biped-test-paper-figures-" + tag + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

void expect_image(const fs::path& dir, const std::string& stem) {
  for (const char* e : {".png", ".svg", ".gp", ".dat"}) {
    const fs::path p = dir / "figures" / (stem + e);
    ASSERT_TRUE(fs::exists(p)) << p;
    EXPECT_GT(fs::file_size(p), std::string(e) == ".png" ? 5000u : 100u) << p;
  }
  EXPECT_EQ(slurp(dir / "figures" / (stem + ".png")).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

// Block k of a Figs. 6-7 data file is sum_l |e_l| of `controller`'s CSV, sample by sample.
void expect_sum_abs_error(const Block& b, const fs::path& csv) {
  const auto c = read_csv(csv);
  ASSERT_EQ(b.rows.size(), c.at("t").size()) << csv;
  const int t = b.col("t"), s = b.col("sum_abs_e");
  for (std::size_t i = 0; i < b.rows.size(); ++i) {
    double sum = 0;
    for (const char* e : {"e1", "e2", "e3", "e4"}) sum += std::abs(c.at(e)[i]);
    EXPECT_EQ(b.rows[i][t], c.at("t")[i]) << csv << " row " << i;
    EXPECT_DOUBLE_EQ(b.rows[i][s], sum) << csv << " row " << i;
  }
}

bool have_gnuplot() { return biped::io::gnuplot_available(); }

}  // namespace

class PaperFiguresFromReproduce : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(temp_dir("reproduce"));
    code_ = run_cli({"reproduce", "--out", dir_->string()}).code;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static fs::path* dir_;
  static int code_;
};
fs::path* PaperFiguresFromReproduce::dir_ = nullptr;
int PaperFiguresFromReproduce::code_ = -1;

TEST_F(PaperFiguresFromReproduce, AreDrawnBesideTheOthers) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not on PATH";
  ASSERT_EQ(code_, 0);
  for (const char* f : {"fig4_stick_diagram", "fig6_paper_form", "fig7_paper_form"}) expect_image(*dir_, f);
  // One step, no trials: no learning curve.
  EXPECT_FALSE(fs::exists(*dir_ / "figures" / "learning_curve.png"));
  // The linear axis: no log scale in the paper-form scripts; Fig. 7 zooms to the hybrid in a second panel.
  const std::string fig7 = slurp(*dir_ / "figures" / "fig7_paper_form.gp");
  EXPECT_EQ(fig7.find("\nset logscale y"), std::string::npos);
  EXPECT_NE(fig7.find("zoomed"), std::string::npos);
  EXPECT_EQ(slurp(*dir_ / "figures" / "fig6_paper_form.gp").find("\nset logscale y"), std::string::npos);
}

TEST_F(PaperFiguresFromReproduce, SumOfAbsoluteErrorsIsTheSumOfTheCsvColumns) {
  ASSERT_EQ(code_, 0);
  // Fig. 6: the hybrid SMC, then the classical SMC; Fig. 7: CTC, then the hybrid SMC.
  const std::vector<std::pair<std::string, std::vector<std::string>>> figures{
      {"fig6_paper_form", {"hybrid_smc", "smc"}}, {"fig7_paper_form", {"ctc", "hybrid_smc"}}};
  for (const auto& [figure, controllers] : figures) {
    const auto blocks = read_blocks(*dir_ / "figures" / (figure + ".dat"));
    ASSERT_EQ(blocks.size(), controllers.size()) << figure;
    for (std::size_t k = 0; k < blocks.size(); ++k) {
      EXPECT_EQ(blocks[k].controller, controllers[k]) << figure;
      expect_sum_abs_error(blocks[k], *dir_ / (controllers[k] + ".csv"));
    }
  }
}

TEST_F(PaperFiguresFromReproduce, StickDiagramIsTheModelsKinematicsAtTheReference) {
  ASSERT_EQ(code_, 0);
  const auto blocks = read_blocks(*dir_ / "figures" / "fig4_stick_diagram.dat");
  ASSERT_EQ(blocks.size(), 2u);
  const auto csv = read_csv(*dir_ / "ctc.csv");
  const auto& t = csv.at("t");
  const biped::Model model(biped::ModelParams::paper());
  const std::vector<std::pair<std::string, biped::Point>> points{{"stance_foot", biped::Point::StanceFoot},
                                                                 {"stance_knee", biped::Point::StanceKnee},
                                                                 {"hip", biped::Point::Hip},
                                                                 {"torso_top", biped::Point::TorsoTop},
                                                                 {"swing_knee", biped::Point::SwingKnee},
                                                                 {"swing_foot", biped::Point::SwingFoot}};
  auto reference_at = [&](double time) {
    std::size_t i = 0;
    while (i < t.size() && t[i] != time) ++i;
    EXPECT_LT(i, t.size()) << "no sample at t = " << time;
    biped::Vec5 q;
    for (int j = 0; j < 5; ++j) q[j] = csv.at("qd" + std::to_string(j)).at(std::min(i, t.size() - 1));
    return biped::to_absolute(q);
  };
  // Nine instants, evenly spaced from the first sample to the last.
  const Block& inst = blocks[0];
  ASSERT_EQ(inst.rows.size(), 9u);
  for (std::size_t k = 0; k < inst.rows.size(); ++k) {
    const double time = inst.rows[k][inst.col("t")];
    EXPECT_NEAR(time, t.front() + (t.back() - t.front()) * static_cast<double>(k) / 8.0, 1e-9);
    const biped::Vec5 theta = reference_at(time);
    for (const auto& [name, point] : points) {
      const biped::Vec2 p = model.position(point, theta);
      EXPECT_NEAR(inst.rows[k][inst.col(name + "_x")], p[0], 1e-12) << name << " at t = " << time;
      EXPECT_NEAR(inst.rows[k][inst.col(name + "_y")], p[1], 1e-12) << name << " at t = " << time;
    }
    EXPECT_EQ(inst.rows[k][inst.col("stance_foot_x")], 0.0);
    EXPECT_EQ(inst.rows[k][inst.col("stance_foot_y")], 0.0);
  }
  // The swing-foot path: every sample.
  const Block& path = blocks[1];
  ASSERT_EQ(path.rows.size(), t.size());
  for (std::size_t i = 0; i < t.size(); i += 50) {
    const biped::Vec2 p = model.position(biped::Point::SwingFoot, reference_at(path.rows[i][0]));
    EXPECT_NEAR(path.rows[i][1], p[0], 1e-12);
    EXPECT_NEAR(path.rows[i][2], p[1], 1e-12);
  }
}

TEST(PaperFigures, LearningCurveIsThePerTrialMetrics) {
  const fs::path dir = temp_dir("learning");
  const auto r = run_cli({"run", std::string(BIPED_SOURCE_DIR) + "/scenarios/learning.yaml", "--set", "trials=3",
                          "--set", "sim.duration_s=0.1", "--out", dir.string()});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  if (have_gnuplot()) expect_image(dir, "learning_curve");
  const auto summary = nlohmann::json::parse(slurp(dir / "summary.json"));
  const auto blocks = read_blocks(dir / "figures" / "learning_curve.dat");
  const std::vector<std::string> names{"learning_hybrid", "smc"};  // summary.json's (sorted) order
  ASSERT_EQ(blocks.size(), names.size());
  for (std::size_t k = 0; k < names.size(); ++k) {
    EXPECT_EQ(blocks[k].controller, names[k]);
    const auto& trials = summary["controllers"][names[k]]["per_trial"];
    const Block& b = blocks[k];
    ASSERT_EQ(b.rows.size(), 3u) << names[k];
    ASSERT_EQ(trials.size(), 3u) << names[k];
    for (std::size_t i = 0; i < 3; ++i) {
      double mx = 0, rms = 0;
      for (const auto& v : trials[i]["max_abs_error"]) mx = std::max(mx, v.get<double>());
      for (const auto& v : trials[i]["rms_error"]) rms = std::max(rms, v.get<double>());
      EXPECT_EQ(b.rows[i][b.col("trial")], static_cast<double>(i + 1));
      EXPECT_DOUBLE_EQ(b.rows[i][b.col("max_abs_error")], mx) << names[k] << " trial " << i + 1;
      EXPECT_DOUBLE_EQ(b.rows[i][b.col("rms_error")], rms) << names[k] << " trial " << i + 1;
      for (int l = 1; l <= 4; ++l) {
        const double c = b.rows[i][b.col("corr" + std::to_string(l))];
        if (trials[i].contains("observer_correlation"))
          EXPECT_DOUBLE_EQ(c, trials[i]["observer_correlation"][l - 1].get<double>()) << names[k];
        else
          EXPECT_TRUE(std::isnan(c)) << names[k];
      }
    }
  }
  fs::remove_all(dir);
}

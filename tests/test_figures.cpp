// Figures (io/figures, `biped plot`): rendered from a real `biped reproduce`
// run and from hand-made run directories (missing and short CSVs).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "biped/scenario/figures.hpp"
#include "biped/scenario/results.hpp"

#include "cli_support.hpp"

namespace fs = std::filesystem;
using biped::io::FigureFormat;
using biped::io::FigureOptions;
using biped::test_support::run_cli;
using biped::test_support::slurp;

namespace {

const std::vector<std::string> kAllFigures{"fig5_tracking",
                                           "fig6_abs_error_hybrid",
                                           "fig7_abs_error_ctc",
                                           "errors_all",
                                           "torques",
                                           "sliding",
                                           "observer",
                                           "ground_reaction",
                                           "wnn_weights",
                                           "fig4_stick_diagram",
                                           "fig6_paper_form",
                                           "fig7_paper_form"};

fs::path temp_dir(const std::string& tag) {
  const fs::path d = fs::temp_directory_path() / ("biped-test-figures-" + tag + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void expect_png(const fs::path& p) {
  ASSERT_TRUE(fs::exists(p)) << p;
  const std::string bytes = slurp(p);
  EXPECT_GT(bytes.size(), 5000u) << p;
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << p;
}

void expect_svg(const fs::path& p) {
  ASSERT_TRUE(fs::exists(p)) << p;
  EXPECT_NE(slurp(p).find("<svg"), std::string::npos) << p;
}

// A run directory by hand: summary.json naming the controllers, and a CSV
// with the documented columns for those in `with_csv`.
struct FakeController {
  std::string name, kind;
  enum { Full, Missing, HeaderOnly, Truncated } csv = Full;
};

void write_fake_run(const fs::path& dir, const std::vector<FakeController>& cs) {
  nlohmann::ordered_json summary;
  for (const auto& c : cs) {
    summary["controllers"][c.name] = {{"kind", c.kind}, {"status", "completed"}};
    if (c.csv == FakeController::Missing) continue;
    std::ofstream out(dir / (c.name + ".csv"));
    const auto& cols = biped::io::trajectory_columns();
    for (std::size_t i = 0; i < cols.size(); ++i) out << (i ? "," : "") << cols[i].name;
    out << "\n";
    if (c.csv == FakeController::HeaderOnly) continue;
    const int rows = c.csv == FakeController::Truncated ? 3 : 200;
    for (int r = 0; r < rows; ++r) {
      const double t = 0.003 * r;
      for (std::size_t i = 0; i < cols.size(); ++i) {
        const double v = i == 0 ? t : std::sin(10 * t + static_cast<double>(i)) * (c.kind == "ctc" ? 1e-2 : 1e-5) + 0.0;
        out << (i ? "," : "") << v;
      }
      out << "\n";
    }
    if (c.csv == FakeController::Truncated) out << "0.01,0.2\n";  // cut short mid-row
  }
  std::ofstream(dir / "summary.json") << summary.dump(2) << "\n";
}

bool have_gnuplot() { return biped::io::gnuplot_available(); }

}  // namespace

// One real run shared by the tests below (about a second).
class FiguresFromReproduce : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(temp_dir("reproduce"));
    const auto r = run_cli({"reproduce", "--out", dir_->string()});
    code_ = r.code;
    std::ofstream(*dir_ / "stdout.txt") << r.out << r.err;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static fs::path* dir_;
  static int code_;
};
fs::path* FiguresFromReproduce::dir_ = nullptr;
int FiguresFromReproduce::code_ = -1;

TEST_F(FiguresFromReproduce, ReproduceDrawsTheFigures) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not on PATH";
  ASSERT_EQ(code_, 0) << slurp(*dir_ / "stdout.txt");
  const std::string out = slurp(*dir_ / "stdout.txt");
  for (const auto& f : kAllFigures) {
    expect_png(*dir_ / "figures" / (f + ".png"));
    expect_svg(*dir_ / "figures" / (f + ".svg"));
    EXPECT_TRUE(fs::exists(*dir_ / "figures" / (f + ".gp"))) << f;
    EXPECT_NE(out.find(f + ".png"), std::string::npos) << "reproduce does not list " << f << ".png:\n" << out;
  }
}

TEST_F(FiguresFromReproduce, RenderFiguresWritesEveryFigureInBothFormats) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not on PATH";
  ASSERT_TRUE(fs::exists(*dir_ / "summary.json")) << slurp(*dir_ / "stdout.txt");
  std::vector<std::string> warnings;
  FigureOptions opt;
  opt.warn = [&](const std::string& w) { warnings.push_back(w); };
  const auto files = biped::io::render_figures(*dir_, opt);
  EXPECT_EQ(files.size(), 2 * kAllFigures.size());
  for (const auto& f : kAllFigures) {
    expect_png(*dir_ / "figures" / (f + ".png"));
    expect_svg(*dir_ / "figures" / (f + ".svg"));
  }
  for (const auto& w : warnings) ADD_FAILURE() << "unexpected warning: " << w;
}

TEST_F(FiguresFromReproduce, PlotCommandRedrawsOneFormat) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not on PATH";
  ASSERT_TRUE(fs::exists(*dir_ / "summary.json"));
  fs::remove_all(*dir_ / "figures");
  EXPECT_EQ(run_cli({"plot", dir_->string(), "--format", "svg"}).code, 0);
  for (const auto& f : kAllFigures) {
    expect_svg(*dir_ / "figures" / (f + ".svg"));
    EXPECT_FALSE(fs::exists(*dir_ / "figures" / (f + ".png"))) << f;
  }
}

TEST(FiguresCli, PlotWithoutARunIsBadInput) {
  EXPECT_EQ(run_cli({"plot", "/nonexistent"}).code, 2);
  const fs::path empty = temp_dir("empty");
  EXPECT_EQ(run_cli({"plot", empty.string()}).code, 2);
  EXPECT_NE(run_cli({"plot", empty.string(), "--format", "jpg"}).code, 0);
  fs::remove_all(empty);
}

TEST(Figures, FormatNames) {
  FigureFormat f{};
  ASSERT_TRUE(biped::io::figure_format_from_string("svg", f));
  EXPECT_EQ(f, FigureFormat::Svg);
  ASSERT_TRUE(biped::io::figure_format_from_string("both", f));
  EXPECT_EQ(f, FigureFormat::Both);
  EXPECT_FALSE(biped::io::figure_format_from_string("jpg", f));
}

TEST(Figures, MissingGnuplotIsAClearErrorAndTheScriptsStay) {
  const fs::path dir = temp_dir("nognuplot");
  write_fake_run(dir, {{"ctc", "ctc"}, {"hybrid_smc", "hybrid_smc"}});
  FigureOptions opt;
  opt.gnuplot = "/nonexistent/bin/gnuplot";
  try {
    biped::io::render_figures(dir, opt);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "gnuplot not found: install gnuplot-nox (scripts/install-deps.sh)");
  }
  EXPECT_TRUE(fs::exists(dir / "figures" / "fig5_tracking.gp"));
  EXPECT_TRUE(fs::exists(dir / "figures" / "observer.gp"));
  fs::remove_all(dir);
}

TEST(Figures, MissingAndShortCsvsAreNamedAndLeftOut) {
  const fs::path dir = temp_dir("partial");
  write_fake_run(dir, {{"my_ctc", "ctc"},
                       {"hyb", "hybrid_smc", FakeController::Missing},
                       {"smc", "smc", FakeController::HeaderOnly},
                       {"smc2", "smc", FakeController::Truncated}});
  std::vector<std::string> warnings;
  FigureOptions opt;
  opt.warn = [&](const std::string& w) { warnings.push_back(w); };
  const auto scripts = biped::io::write_figure_scripts(dir, opt);
  std::string all;
  for (const auto& w : warnings) all += w + "\n";
  EXPECT_NE(all.find((dir / "hyb.csv").string() + ": missing"), std::string::npos) << all;
  EXPECT_NE(all.find((dir / "smc.csv").string() + ": 0 data rows"), std::string::npos) << all;
  EXPECT_NE(all.find((dir / "smc2.csv").string() + ":5:"), std::string::npos) << all;
  // Only CTC has data: no hybrid figures, no sliding variables.
  std::vector<std::string> names;
  for (const auto& s : scripts) names.push_back(s.stem().string());
  EXPECT_EQ(names, (std::vector<std::string>{"fig5_tracking", "fig7_abs_error_ctc", "errors_all", "torques",
                                             "ground_reaction", "fig4_stick_diagram", "fig7_paper_form"}));
  // The name is shown as written, not as enhanced-text markup (my_ctc, not my subscript ctc): the
  // string's value is my\_ctc, written in a double-quoted gnuplot literal with its backslash doubled.
  EXPECT_NE(slurp(dir / "figures" / "torques.gp").find("my\\\\_ctc (CTC)"), std::string::npos);
  if (have_gnuplot()) {
    const auto files = biped::io::render_figures(dir, opt);
    EXPECT_EQ(files.size(), 2 * names.size());
    for (const auto& n : names) expect_png(dir / "figures" / (n + ".png"));
  }
  fs::remove_all(dir);
}

TEST(Figures, NoDataAtAllThrowsNamingTheFiles) {
  const fs::path dir = temp_dir("nodata");
  write_fake_run(dir, {{"ctc", "ctc", FakeController::Missing}});
  FigureOptions opt;
  opt.warn = [](const std::string&) {};
  try {
    biped::io::write_figure_scripts(dir, opt);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "ctc.csv").string()), std::string::npos) << e.what();
  }
  fs::remove(dir / "summary.json");
  try {
    biped::io::write_figure_scripts(dir, opt);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("summary.json"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(Figures, ControllerNamesFromASummaryRunNothing) {
  // biped writes only plain names, but summary.json is a file anyone can edit: a name
  // goes into the scripts' titles and comments, and must stay text there.
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not on PATH";
  const fs::path dir = temp_dir("hostile-names");
  const std::vector<std::string> names{"obs\nsystem('touch MARKER')", "x'.system('touch MARKER').'y", "'lead",
                                       "a\"`touch MARKER`\"b"};
  write_fake_run(dir, {{names[0], "hybrid_smc"},
                       {names[1], "hybrid_smc"},
                       {names[2], "ctc"},
                       {names[3], "smc"},
                       {"../escape", "ctc", FakeController::Missing}});
  std::vector<std::string> warnings;
  FigureOptions opt;
  opt.format = FigureFormat::Png;
  opt.warn = [&](const std::string& w) { warnings.push_back(w); };
  const auto files = biped::io::render_figures(dir, opt);
  EXPECT_FALSE(fs::exists(dir / "MARKER"));
  EXPECT_FALSE(fs::exists(dir / "figures" / "MARKER"));
  for (const char* f : {"fig5_tracking", "observer", "observer_x_.system__touch_MARKER__._y", "fig7_abs_error_ctc"})
    expect_png(dir / "figures" / (std::string(f) + ".png"));
  std::string all;
  for (const auto& w : warnings) all += w + "\n";
  EXPECT_NE(all.find("controller name ../escape is not a file name; controller ../escape left out"), std::string::npos)
      << all;
  fs::remove_all(dir);
}

// Hostile names over every subcommand that reads, writes or plots: quotes,
// backquotes, $(...), ; | (each trying to run `touch MARKER` through a shell or
// through gnuplot), a space, a newline, non-ASCII, invalid UTF-8, a leading '-',
// used at once as input files, input folders and output folders. Every case
// asserts that no MARKER file ever appears, that the command completes with its
// files and figures (non-empty PNGs), and that a name that is not plain text is
// shown only as io::display_path prints it (a newline cannot forge a line).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "biped/io/output.hpp"

#include "cli_support.hpp"

namespace fs = std::filesystem;
using namespace biped::test_support;
using biped::io::display_path;

namespace {

const fs::path kSource = BIPED_SOURCE_DIR;

struct Hostile {
  const char* id;
  std::string name;
};

// gtest prints a parameter in the test's name: the id, not the bytes.
void PrintTo(const Hostile& h, std::ostream* os) { *os << h.id; }

const std::vector<Hostile> kNames{
    {"single_quote", "x'.system('touch MARKER').'y"},  // breaks out of a gnuplot '...' literal
    {"double_quote", "x\"`touch MARKER`\"y"},          // out of "...", then gnuplot's backquote substitution
    {"backquote", "a`touch MARKER`b"},
    {"dollar_paren", "$(touch MARKER)"},
    {"semicolon", "a;touch MARKER"},
    {"pipe", "a|touch MARKER"},
    {"space", "with space"},
    {"newline", "new\nline system('touch MARKER')"},  // a second line of a script or a message
    {"non_ascii", "\xc3\xa9 \xce\x94"},               // é Δ
    {"invalid_utf8", "bad\xff"},
    {"leading_dash", "-lead"},
};

const char* kOneController = R"(name: hostile
sim: {duration_s: 0.05}
controllers:
  - {name: ctc, kind: ctc}
)";

const char* kCampaign = R"(name: hostile_mc
campaign: {runs: 2, seed: 1}
uncertainty:
  torso_mass_amplitude: {uniform: [0.0, 0.4]}
sim: {duration_s: 0.05}
controllers:
  - {name: ctc, kind: ctc}
)";

// The campaign tuned: kp over its two robots, two generations of four.
const char* kTuneSection = R"(tune:
  controller: ctc
  robots: 2
  budget: 8
  population: 4
  parameters:
    ctc.kp: {min: 100, max: 10000, scale: log}
)";

// The figures of a one-controller (CTC) run.
const std::vector<std::string> kCtcFigures{"fig5_tracking",   "fig7_abs_error_ctc", "errors_all",     "torques",
                                           "ground_reaction", "fig4_stick_diagram", "fig7_paper_form"};

class HostilePath : public ::testing::TestWithParam<Hostile> {
 protected:
  void SetUp() override {
    root_ =
        fs::temp_directory_path() / ("biped-hostile-" + std::string(GetParam().id) + "-" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_ / name());
    std::ofstream(root_ / in("scenario")) << kOneController;
    std::ofstream(root_ / in("campaign")) << kCampaign;
    std::ofstream(root_ / in("tune")) << kCampaign << kTuneSection;
    fs::copy_file(kSource / "scenarios/walk.yaml", root_ / in("walk"));
  }
  void TearDown() override {
    EXPECT_FALSE(marker_found()) << "a name ran a command";
    fs::remove_all(root_);
  }

  const std::string& name() const { return GetParam().name; }
  // Input files live in the folder NAME and are named NAME<tag>.yaml.
  std::string in(const std::string& tag) const { return name() + "/" + name() + tag + ".yaml"; }
  // An output folder NAME<tag> (a leading '-' stays leading).
  std::string out(const std::string& tag) const { return name() + tag; }

  CliResult cli(const std::vector<std::string>& args) {
    CliOptions o;
    o.cwd = root_;
    return run_cli(args, o);
  }

  bool marker_found() const {
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(root_, ec); it != fs::recursive_directory_iterator(); ++it)
      if (it->path().filename() == "MARKER") return true;
    return false;
  }

  // Exit 0, and a name that is not plain text appears only as display_path shows it.
  void expect_ok(const CliResult& r, bool check_text = true) {
    EXPECT_EQ(r.code, 0) << "stdout:\n" << r.out << "\nstderr:\n" << r.err;
    if (!check_text || display_path(name()) == name()) return;
    EXPECT_EQ(r.out.find(name()), std::string::npos) << "raw name in stdout:\n" << r.out;
    EXPECT_EQ(r.err.find(name()), std::string::npos) << "raw name in stderr:\n" << r.err;
  }
  void expect_file(const fs::path& rel) {
    const fs::path p = root_ / rel;
    std::error_code ec;
    EXPECT_TRUE(fs::is_regular_file(p)) << display_path(rel);
    EXPECT_GT(fs::file_size(p, ec), 0u) << display_path(rel);
  }
  void expect_pngs(const fs::path& dir, const std::vector<std::string>& stems) {
    for (const auto& s : stems) expect_file(dir / (s + ".png"));
  }

  fs::path root_;
};

TEST_P(HostilePath, Reproduce) {
  const auto r = cli({"reproduce", "--out=" + out("repro")});
  expect_ok(r);
  EXPECT_NE(r.out.find("wrote 4 files to " + display_path(fs::path(out("repro")) / "")), std::string::npos) << r.out;
  for (const char* f : {"ctc.csv", "smc.csv", "hybrid_smc.csv", "summary.json"})
    expect_file(fs::path(out("repro")) / f);
  expect_pngs(
      fs::path(out("repro")) / "figures",
      {"fig5_tracking", "fig6_abs_error_hybrid", "fig7_abs_error_ctc", "errors_all", "torques", "sliding", "observer",
       "ground_reaction", "wnn_weights", "fig4_stick_diagram", "fig6_paper_form", "fig7_paper_form"});
}

TEST_P(HostilePath, RunThenPlot) {
  const auto r = cli({"run", "--out=" + out("run"), "--", in("scenario")});
  expect_ok(r);
  const fs::path dir = out("run");
  for (const char* f : {"ctc.csv", "summary.json", "scenario.resolved.yaml"}) expect_file(dir / f);
  expect_pngs(dir / "figures", kCtcFigures);
  // The file name is kept in summary.json (invalid UTF-8 as U+FFFD, still valid JSON).
  const auto summary = nlohmann::json::parse(slurp(root_ / dir / "summary.json"));
  if (display_path(name()) == name() || name().find('\n') != std::string::npos) {
    EXPECT_EQ(summary["scenario_file"], in("scenario"));
  }

  fs::remove_all(root_ / dir / "figures");
  const auto p = cli({"plot", "--format", "png", "--", dir.string()});
  expect_ok(p);
  expect_pngs(dir / "figures", kCtcFigures);
  EXPECT_NE(p.out.find(display_path(dir / "figures" / "fig5_tracking.png")), std::string::npos) << p.out;
}

TEST_P(HostilePath, RunJson) {
  const auto r = cli({"run", "--json", "--no-plots", "--out=" + out("json"), "--", in("scenario")});
  expect_ok(r, false);  // the JSON holds the name as a JSON string
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["scenario"], "hostile");
  if (name().find('\xff') == std::string::npos) {
    EXPECT_EQ(j["scenario_file"], in("scenario"));
  }
}

TEST_P(HostilePath, WalkThenAnimate) {
  const auto w = cli({"walk", "--steps", "2", "--quiet", "--out=" + out("walk"), "--", in("walk")});
  expect_ok(w);
  const fs::path dir = out("walk");
  for (const char* f : {"run.csv", "steps.csv", "summary.json", "scenario.resolved.yaml"}) expect_file(dir / f);
  EXPECT_NE(w.out.find("wrote " + display_path(dir / "run.csv")), std::string::npos) << w.out;

  const auto a = cli({"animate", "--", dir.string()});
  expect_ok(a);
  expect_file(dir / "walk.gif");
  expect_pngs(dir, {"frame", "limit_cycle"});
}

// biped view of a walk and of a campaign under the name, the page written beside it and elsewhere.
TEST_P(HostilePath, View) {
  const auto w = cli({"walk", "--steps", "2", "--quiet", "--no-plots", "--out=" + out("vwalk"), "--", in("walk")});
  expect_ok(w);
  const fs::path dir = out("vwalk");
  const auto v = cli({"view", "--", dir.string()});
  expect_ok(v);
  EXPECT_NE(v.out.find("wrote " + display_path(dir / "view.html")), std::string::npos) << v.out;
  expect_file(dir / "view.html");
  const fs::path page = fs::path(out("vpages")) / (name() + ".html");
  const auto v2 = cli({"view", "--out=" + page.string(), "--", dir.string()});
  expect_ok(v2);
  expect_file(page);
  // The page links run.csv through the hostile folder's name, percent-encoded.
  const std::string html = slurp(root_ / page);
  EXPECT_NE(html.find("/run.csv\""), std::string::npos);
  if (name().find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_.~") !=
      std::string::npos)
    EXPECT_EQ(html.find("../" + name() + "vwalk/run.csv"), std::string::npos) << "a raw name in a link";

  const auto m =
      cli({"mc", "--runs", "2", "--threads", "1", "--no-plots", "--out=" + out("vmc"), "--", in("campaign")});
  expect_ok(m);
  const auto vm = cli({"view", "--", out("vmc")});
  expect_ok(vm);
  expect_file(fs::path(out("vmc")) / "view.html");
}

TEST_P(HostilePath, WalkCompareBlend) {
  const auto w =
      cli({"walk", "--steps", "2", "--quiet", "--compare-blend", "0.4", "--out=" + out("blend"), "--", in("walk")});
  expect_ok(w);
  const fs::path dir = out("blend");
  for (const char* sub : {"before", "after"}) expect_file(dir / sub / "run.csv");
  expect_pngs(dir, {"contact_before_after"});
}

TEST_P(HostilePath, GaitAnalysis) {
  // One Newton iteration: the point is the path, and a full analysis takes a minute under ASan.
  const auto r = cli({"gait-analysis", "--warmup", "1", "--max-iter", "1", "--json", "--", in("walk")});
  EXPECT_TRUE(r.code == 0 || r.code == 1) << r.err;  // 1: not a stable cycle after one warm-up step
  EXPECT_TRUE(nlohmann::json::parse(r.out).contains("spectral_radius"));
}

TEST_P(HostilePath, McThenMerge) {
  const auto m = cli({"mc", "--runs", "2", "--threads", "1", "--out=" + out("mc"), "--", in("campaign")});
  expect_ok(m);
  for (const char* f : {"samples.csv", "summary.json"}) expect_file(fs::path(out("mc")) / f);
  expect_pngs(fs::path(out("mc")) / "figures", {"max_abs_error_0"});

  const auto g = cli({"mc-merge", "--out=" + out("merged"), "--", out("mc")});
  expect_ok(g);
  for (const char* f : {"samples.csv", "summary.json"}) expect_file(fs::path(out("merged")) / f);
  expect_pngs(fs::path(out("merged")) / "figures", {"max_abs_error_0"});
}

TEST_P(HostilePath, Compare) {
  const auto r = cli({"compare", "--out=" + out("cmp"), "--", in("scenario")});
  expect_ok(r);
  for (const char* f : {"benchmark.md", "benchmark.json", "error_vs_chattering.png"})
    expect_file(fs::path(out("cmp")) / f);
  const auto j = nlohmann::json::parse(slurp(root_ / out("cmp") / "benchmark.json"));
  EXPECT_EQ(j["rows"].size(), 1u);
}

// A walking file (walk.yaml cut to 2 steps) and a campaign compared under hostile names.
TEST_P(HostilePath, CompareWalkAndCampaign) {
  std::string walk = slurp(root_ / in("walk"));
  walk.replace(walk.find("steps: 50"), 9, "steps: 2");
  std::ofstream(root_ / in("walk2")) << walk;
  const auto r =
      cli({"compare", "--runs", "2", "--threads", "1", "--out=" + out("cmpk"), "--", in("walk2"), in("campaign")});
  expect_ok(r);
  const fs::path dir = out("cmpk");
  for (const char* f : {"benchmark.md", "benchmark.json", "error_vs_chattering.png", "campaign_success.png",
                        "hostile_mc_mc/samples.csv", "hostile_mc_mc/summary.json"})
    expect_file(dir / f);
  const auto j = nlohmann::json::parse(slurp(root_ / dir / "benchmark.json"));
  EXPECT_EQ(j["walking_rows"].size(), 1u);
  EXPECT_EQ(j["campaign_rows"].size(), 1u);
  if (name().find('\xff') == std::string::npos) EXPECT_EQ(j["campaign_rows"][0]["file"], in("campaign"));
}

TEST_P(HostilePath, TuneThenRunBest) {
  const auto t = cli({"tune", "--threads", "1", "--out=" + out("tune"), "--", in("tune")});
  expect_ok(t);
  const fs::path dir = out("tune");
  for (const char* f : {"history.csv", "summary.json", "best.yaml", "resume.json"}) expect_file(dir / f);
  expect_pngs(dir, {"convergence"});
  const auto r = cli({"run", "--no-plots", "--out=" + out("tunerun"), "--", (dir / "best.yaml").string()});
  expect_ok(r);
  expect_file(fs::path(out("tunerun")) / "samples.csv");
  const auto again = cli({"tune", "--threads", "1", "--resume", dir.string()});
  expect_ok(again);
}

TEST_P(HostilePath, Validate) {
  const auto r = cli({"validate", "--resolved", "--", in("scenario")});
  expect_ok(r);
  EXPECT_NE(r.out.find("name: \"hostile\""), std::string::npos) << r.out;
}

// A missing input named by a hostile path: exit 2 and one line naming it as display_path does.
TEST_P(HostilePath, MissingInputsAreNamed) {
  const fs::path missing = out("nothing");
  const struct {
    std::vector<std::string> args;
    fs::path named;
  } cases[] = {{{"plot", "--", missing.string()}, missing},
               {{"animate", "--", missing.string()}, missing},
               {{"view", "--", missing.string()}, missing}};
  for (const auto& c : cases) {
    const auto r = cli(c.args);
    EXPECT_EQ(r.code, 2) << c.args[0] << ": " << r.err;
    EXPECT_EQ(lines_of(r.err).size(), 1u) << c.args[0] << ": " << r.err;
    EXPECT_NE(r.err.find(display_path(c.named)), std::string::npos) << c.args[0] << ": " << r.err;
  }
}

// An output folder in the way of a hostile name: exit 3, one line naming it.
TEST_P(HostilePath, OutputInTheWayIsNamed) {
  std::ofstream(root_ / out("file")) << "a file, not a folder\n";
  const auto r = cli({"run", "--no-plots", "--out=" + out("file"), "--", in("scenario")});
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_EQ(lines_of(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find(display_path(out("file")) + ": exists and is not a directory"), std::string::npos) << r.err;
}

INSTANTIATE_TEST_SUITE_P(Names, HostilePath, ::testing::ValuesIn(kNames),
                         [](const ::testing::TestParamInfo<Hostile>& i) { return std::string(i.param.id); });

}  // namespace

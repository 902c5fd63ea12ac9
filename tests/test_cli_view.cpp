// `biped view DIR` end to end (the browser checks are tests/browser/view_browser.py):
// a page for every kind of folder, the data it carries (decimated, impacts kept,
// links relative to the page), markup from a folder's files escaped, and bad
// input (not biped's, empty, truncated, unfinished) refused with exit 2, one
// line naming the path and no page written; an unwritable page is exit 3.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "biped/io/output.hpp"
#include "cli_support.hpp"

namespace fs = std::filesystem;
using namespace biped::test_support;

namespace {

const fs::path kSource = BIPED_SOURCE_DIR;

class CliView : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = fresh_test_dir("biped-view"); }
  void TearDown() override { fs::remove_all(dir_); }
  CliResult cli(const std::vector<std::string>& args) { return run_cli(args, in_folder(dir_)); }
  void ok(const CliResult& r) { ASSERT_EQ(r.code, 0) << r.out << r.err; }
  // The page's data: the JSON of <script id="biped-data">.
  static nlohmann::json data_of(const std::string& html) {
    const std::string open = "<script type=\"application/json\" id=\"biped-data\">";
    const auto a = html.find(open);
    const auto b = html.find("</script>", a);
    EXPECT_NE(a, std::string::npos);
    return nlohmann::json::parse(html.substr(a + open.size(), b - a - open.size()));
  }
  // Exit 2, one line on stderr naming `named`, and no page (nor a temporary one) in `folder`.
  void refused(const CliResult& r, const std::string& named, const fs::path& folder) {
    EXPECT_EQ(r.code, 2) << r.out << r.err;
    EXPECT_EQ(lines_of(r.err).size(), 1u) << r.err;
    EXPECT_NE(r.err.find(named), std::string::npos) << r.err;
    std::error_code ec;
    for (auto it = fs::directory_iterator(folder, ec); !ec && it != fs::directory_iterator(); ++it)
      EXPECT_EQ(it->path().filename().string().rfind("view.html", 0), std::string::npos) << it->path();
  }
  fs::path dir_;
};

TEST_F(CliView, EveryKindOfFolderGetsAPage) {
  ok(cli({"reproduce", "--out", "rep", "--no-plots"}));
  ok(cli(
      {"walk", (kSource / "scenarios/walk.yaml").string(), "--steps", "3", "--out", "walk", "--quiet", "--no-plots"}));
  ok(cli({"walk", (kSource / "scenarios/walk_learning.yaml").string(), "--steps", "1", "--out", "two", "--quiet",
          "--no-plots"}));
  ok(cli({"mc", (kSource / "scenarios/paper_mc.yaml").string(), "--runs", "3", "--threads", "1", "--out", "mc",
          "--no-plots"}));
  ok(cli({"compare", (kSource / "scenarios/paper.yaml").string(), (kSource / "scenarios/paper_mc.yaml").string(),
          "--runs", "2", "--threads", "1", "--out", "cmp", "--no-plots"}));
  const struct {
    const char* folder;
    const char* kind;
    std::size_t tracks;
  } cases[] = {
      {"rep", "run", 3}, {"walk", "walk", 1}, {"two", "walk", 2}, {"mc", "campaign", 0}, {"cmp", "compare", 0}};
  for (const auto& c : cases) {
    const auto r = cli({"view", c.folder});
    ok(r);
    EXPECT_NE(r.out.find(std::string("wrote ") + c.folder + "/view.html"), std::string::npos) << r.out;
    const std::string html = slurp(dir_ / c.folder / "view.html");
    EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u) << c.folder;
    EXPECT_NE(html.find("uPlot"), std::string::npos) << c.folder;
    EXPECT_EQ(html.find("http://"), std::string::npos) << c.folder << ": the page must not reach the network";
    const auto d = data_of(html);
    EXPECT_EQ(d["kind"], c.kind) << c.folder;
    if (c.tracks) EXPECT_EQ(d["robot"]["tracks"].size(), c.tracks) << c.folder;
    // The page is one of the folder's files: a rerun of its command replaces it.
    const auto m = biped::io::read_manifest(dir_ / c.folder);
    EXPECT_NE(std::find(m.files.begin(), m.files.end(), "view.html"), m.files.end()) << c.folder;
  }
  const auto walk = data_of(slurp(dir_ / "walk/view.html"))["robot"]["tracks"][0];
  EXPECT_EQ(walk["impacts"].size(), 3u);  // three finished steps, three touchdowns
  EXPECT_EQ(walk["steps"]["rows"], 3);
  EXPECT_EQ(walk["data"]["link"], "./run.csv");
  const auto mc = data_of(slurp(dir_ / "mc/view.html"))["campaign"];
  EXPECT_EQ(mc["samples"]["shown"], 3);
  EXPECT_NE(mc["command"].get<std::string>().find("--sample {K}"), std::string::npos);
  EXPECT_EQ(data_of(slurp(dir_ / "cmp/view.html"))["compare"]["campaigns"].size(), 1u);
}

// A 5-step walk shown with 1000 points: every stride-th sample plus both sides of every impact.
TEST_F(CliView, DecimationKeepsEveryImpact) {
  ok(cli({"walk", (kSource / "scenarios/walk.yaml").string(), "--steps", "5", "--out", "w", "--quiet", "--no-plots"}));
  ok(cli({"view", "w", "--max-points", "1000", "--out", "pages/w.html"}));
  const auto tr = data_of(slurp(dir_ / "pages/w.html"))["robot"]["tracks"][0];
  EXPECT_GT(tr["data"]["stride"].get<int>(), 1);
  EXPECT_EQ(tr["data"]["shown"], tr["t"].size());
  EXPECT_LT(tr["t"].size(), 1000u + 2 * 5 + 1);
  EXPECT_EQ(tr["data"]["link"], "../w/run.csv");  // relative to the page's folder
  std::size_t changes = 0;
  for (std::size_t i = 1; i < tr["step"].size(); ++i)
    if (tr["step"][i] != tr["step"][i - 1]) {
      ++changes;
      EXPECT_EQ(tr["t"][i], tr["t"][i - 1]) << "the samples before and after an impact share its time";
    }
  EXPECT_EQ(changes, 5u);
  // A page outside the folder leaves the folder's manifest alone.
  const auto m = biped::io::read_manifest(dir_ / "w");
  EXPECT_EQ(std::find(m.files.begin(), m.files.end(), "w.html"), m.files.end());
}

// Names and texts from a folder's files are data: escaped for the page, never markup or script.
TEST_F(CliView, MarkupInTheDataIsEscaped) {
  ok(cli({"reproduce", "--out", "rep", "--no-plots"}));
  const std::string evil = "<img src=x onerror=alert(1)>";
  auto summary = nlohmann::json::parse(slurp(dir_ / "rep/summary.json"));
  summary["scenario"] = "</script><script>alert(2)</script>";
  summary["controllers"] = {{evil, summary["controllers"]["ctc"]}};
  summary["controllers"][evil]["reason"] = "<!-- <script>";
  std::ofstream(dir_ / "rep/summary.json") << summary.dump();
  fs::rename(dir_ / "rep/ctc.csv", dir_ / "rep" / (evil + ".csv"));
  ok(cli({"view", "rep"}));
  const std::string html = slurp(dir_ / "rep/view.html");
  EXPECT_EQ(html.find("<img"), std::string::npos);
  EXPECT_EQ(html.find("alert(2)</script>"), std::string::npos);
  EXPECT_EQ(html.find("<!-- <script>"), std::string::npos);
  EXPECT_NE(html.find("<title>biped view: &lt;/script&gt;&lt;script&gt;alert(2)&lt;/script&gt;"), std::string::npos);
  const auto d = data_of(html);  // still the same strings once parsed
  EXPECT_EQ(d["robot"]["tracks"][0]["name"], evil);
  EXPECT_EQ(d["robot"]["tracks"][0]["data"]["link"], "./%3Cimg%20src%3Dx%20onerror%3Dalert%281%29%3E.csv");
}

TEST_F(CliView, NotAnOutputFolderIsRefused) {
  fs::create_directories(dir_ / "empty");
  refused(cli({"view", "empty"}), "empty: not an output folder of biped", dir_ / "empty");
  refused(cli({"view", "missing"}), "missing: no such folder", dir_);
  std::ofstream(dir_ / "file") << "x";
  refused(cli({"view", "file"}), "file: not a folder", dir_);
  fs::create_directories(dir_ / "junk");
  std::ofstream(dir_ / "junk/summary.json") << "{\"hello\": 1}";
  refused(cli({"view", "junk"}), "junk/summary.json: no 'controllers' object", dir_ / "junk");
  std::ofstream(dir_ / "junk/summary.json") << "{not json";
  refused(cli({"view", "junk"}), "junk/summary.json: invalid JSON", dir_ / "junk");
}

TEST_F(CliView, TruncatedOrEditedCsvIsNamedWithItsLine) {
  ok(cli({"reproduce", "--out", "rep", "--no-plots"}));
  const std::string csv = slurp(dir_ / "rep/smc.csv");
  std::ofstream(dir_ / "rep/smc.csv", std::ios::binary) << csv.substr(0, csv.size() / 2);  // cut mid-row
  const auto r = cli({"view", "rep"});
  refused(r, "rep/smc.csv:", dir_ / "rep");
  EXPECT_NE(r.err.find("truncated file?"), std::string::npos) << r.err;

  ok(cli({"walk", (kSource / "scenarios/walk.yaml").string(), "--steps", "2", "--out", "w", "--quiet", "--no-plots"}));
  std::string run = slurp(dir_ / "w/run.csv");
  run.replace(run.find('\n') + 1, 1, "x");  // the first row's t
  std::ofstream(dir_ / "w/run.csv", std::ios::binary) << run;
  refused(cli({"view", "w"}), "w/run.csv:2: column 't' is not a number", dir_ / "w");
  fs::remove(dir_ / "w/run.csv");
  refused(cli({"view", "w"}), "w/run.csv: missing", dir_ / "w");
}

// A sample rerun into DIR/sample_K (the command the page shows) is linked from the campaign's page.
TEST_F(CliView, ACampaignLinksTheRunsOfItsSamples) {
  const std::string file = (kSource / "scenarios/paper_mc.yaml").string();
  ok(cli({"mc", file, "--runs", "3", "--threads", "1", "--out", "mc", "--no-plots"}));
  ok(cli({"view", "mc"}));
  auto c = data_of(slurp(dir_ / "mc/view.html"))["campaign"];
  EXPECT_TRUE(c["sample_runs"].empty());
  std::string cmd = c["command"];
  cmd.replace(cmd.find("{K}"), 3, "1");
  EXPECT_EQ(cmd.rfind("biped mc " + file + " --runs 3 --seed 1 --sample 1 --out ", 0), 0u) << cmd;
  EXPECT_NE(cmd.find("/mc/sample_{K}"), std::string::npos) << cmd;
  ok(cli({"mc", file, "--runs", "3", "--sample", "1", "--out", "mc/sample_1", "--no-plots"}));
  ok(cli({"view", "mc"}));
  EXPECT_EQ(data_of(slurp(dir_ / "mc/view.html"))["campaign"]["sample_runs"]["1"], "./sample_1/");
  ok(cli({"view", "mc/sample_1"}));
  ok(cli({"view", "mc"}));
  c = data_of(slurp(dir_ / "mc/view.html"))["campaign"];
  EXPECT_EQ(c["sample_runs"]["1"], "./sample_1/view.html");
  EXPECT_EQ(data_of(slurp(dir_ / "mc/sample_1/view.html"))["kind"], "run");
}

TEST_F(CliView, UnfinishedCampaignIsRefusedWithItsResume) {
  ok(cli({"mc", (kSource / "scenarios/paper_mc.yaml").string(), "--runs", "2", "--threads", "1", "--out", "mc",
          "--no-plots"}));
  fs::remove(dir_ / "mc/summary.json");
  refused(cli({"view", "mc"}), "biped mc --resume mc", dir_ / "mc");
}

// A design folder holds a gait, not a motion: view says how to walk it and view the walk.
TEST_F(CliView, ADesignFolderNamesTheWalkToView) {
  ok(cli({"design", (kSource / "scenarios/design_rabbit.yaml").string(), "--out", "design"}));
  refused(cli({"view", "design"}), "`biped run design/walk.yaml --out WALK && biped view WALK`", dir_ / "design");
}

TEST_F(CliView, AnUnwritablePageIsAnOutputError) {
  ok(cli({"reproduce", "--out", "rep", "--no-plots"}));
  fs::create_directories(dir_ / "taken.html");
  const auto r = cli({"view", "rep", "--out", "taken.html"});
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("taken.html"), std::string::npos) << r.err;
  std::ofstream(dir_ / "blocker") << "a file";
  const auto r2 = cli({"view", "rep", "--out", "blocker/page.html"});
  EXPECT_EQ(r2.code, 3) << r2.err;
  EXPECT_NE(r2.err.find("blocker: exists and is not a directory"), std::string::npos) << r2.err;
  EXPECT_EQ(cli({"view", "rep", "--max-points", "1"}).code, 2);
}

}  // namespace

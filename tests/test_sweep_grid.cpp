// A grid sweep (campaign.sweep.grid): every value of the sweep's key at every
// value of a second key, on the same robots. Its cells are laid out as
// specified (sample i: robot i / (V G), values[c % V], grid_values[c / V]); a
// cell's statistics are those of the one-key sweep with the grid's value in the
// file; margins per grid value in summary.json, the text table and `biped
// compare`; shards merge to the same rows; bad grids are named with exit 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "biped/io/gnuplot.hpp"
#include "cli_support.hpp"

namespace fs = std::filesystem;
using biped::test_support::fresh_test_dir;
using biped::test_support::lines_of;
using biped::test_support::run_cli;
using biped::test_support::slurp;
using biped::test_support::write_text;

namespace {

// 4 robots x 2 delays x 2 encoders = 16 samples, 50 ms each at 1 kHz sampled.
const std::string kBody = R"(
uncertainty:
  mass_factor: [{uniform: [1.5, 2.5]}, 2, 1, 2, 2]
sim: {mode: sampled, duration_s: 0.05}
controllers: [{kind: smc}, {name: ctc_matched, kind: ctc, ctc: {kp: 1000010, kd: 2500, ki: 20000}}]
)";
const std::string kGrid =
    "name: grid\ncampaign:\n  runs: 4\n  seed: 2\n  sweep: {key: sensing.delay_s, values: [0, "
    "0.001], grid: {key: sensing.counts_per_rev, values: [0, 4096]}}\n" +
    kBody;
// The one-key sweep with the grid's second value in the file.
const std::string kAt4096 =
    "name: one\ncampaign:\n  runs: 4\n  seed: 2\n  sweep: {key: sensing.delay_s, values: [0, 0.001]}\nsensing: "
    "{counts_per_rev: 4096}\n" +
    kBody;

std::string field(const std::string& l, int k) {
  std::size_t p = 0;
  for (int i = 0; i < k; ++i) p = l.find(',', p) + 1;
  return l.substr(p, l.find(',', p) - p);
}

TEST(SweepGrid, CellsStatisticsAndMarginsPerGridValue) {
  const fs::path d = fresh_test_dir("sweep-grid");
  write_text(d / "grid.yaml", kGrid);
  write_text(d / "one.yaml", kAt4096);
  const auto r = run_cli({"mc", (d / "grid.yaml").string(), "--threads", "2", "--out", (d / "g").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("Sweep of sensing.delay_s at each sensing.counts_per_rev"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("margin at sensing.counts_per_rev = 4096"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(slurp(d / "g" / "summary.json"));
  EXPECT_EQ(j["campaign"]["samples_total"], 16);
  const auto& sw = j["sweep"];
  EXPECT_EQ(sw["grid"]["key"], "sensing.counts_per_rev");
  // samples.csv: both keys first; sample i at delay values[i % 2], counts grid_values[(i % 4) / 2].
  const auto lines = lines_of(slurp(d / "g" / "samples.csv"));
  ASSERT_EQ(lines.size(), 17u);
  EXPECT_EQ(lines[0].rfind("index,sensing.delay_s,sensing.counts_per_rev,", 0), 0u) << lines[0];
  for (int i = 0; i < 16; ++i) {
    EXPECT_EQ(field(lines[i + 1], 1), i % 2 ? "0.001" : "0") << i;
    EXPECT_EQ(field(lines[i + 1], 2), (i % 4) / 2 ? "4096" : "0") << i;
    EXPECT_EQ(field(lines[i + 1], 3), field(lines[i / 4 * 4 + 1], 3)) << "robot " << i / 4 << "'s draw";
  }
  // A cell is the one-key sweep with its grid value in the file, row for row.
  ASSERT_EQ(run_cli({"mc", (d / "one.yaml").string(), "--no-plots", "--out", (d / "o").string()}).code, 0);
  const auto one = nlohmann::json::parse(slurp(d / "o" / "summary.json"))["sweep"];
  for (const char* c : {"smc", "ctc_matched"}) {
    const auto& pv = sw["controllers"][c]["per_value"];
    ASSERT_EQ(pv.size(), 4u);
    for (int v = 0; v < 2; ++v) {
      EXPECT_EQ(pv[v]["grid_value"], 0.0);
      auto cell = pv[2 + v];
      EXPECT_EQ(cell["grid_value"], 4096.0);
      cell.erase("grid_value");
      EXPECT_EQ(cell, one["controllers"][c]["per_value"][v]) << c << " " << v;
    }
    const auto& margins = sw["controllers"][c]["per_grid_value"];
    ASSERT_EQ(margins.size(), 2u);
    EXPECT_EQ(margins[1]["margin"], one["controllers"][c]["margin"]);
    EXPECT_EQ(margins[1]["first_failing"], one["controllers"][c]["first_failing"]);
    EXPECT_FALSE(sw["controllers"][c].contains("margin"));
  }
  if (biped::io::gnuplot::available()) {
    EXPECT_TRUE(fs::exists(d / "g" / "figures" / "fragility.png"));
    EXPECT_NE(slurp(d / "g" / "figures" / "fragility.gp").find("index 1"), std::string::npos);
  }
  // Shards merge to the same rows and sweep block.
  for (const char* s : {"0/2", "1/2"})
    ASSERT_EQ(run_cli({"mc", (d / "grid.yaml").string(), "--no-plots", "--shard", s, "--out",
                       (d / (std::string("s") + s[0])).string()})
                  .code,
              0);
  const auto m =
      run_cli({"mc-merge", "--no-plots", "--out", (d / "m").string(), (d / "s0").string(), (d / "s1").string()});
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_EQ(slurp(d / "g" / "samples.csv"), slurp(d / "m" / "samples.csv"));
  EXPECT_EQ(nlohmann::json::parse(slurp(d / "m" / "summary.json"))["sweep"], sw);
  // compare: a margin row per grid value.
  const auto c = run_cli({"compare", (d / "grid.yaml").string(), "--no-plots", "--out", (d / "c").string()});
  ASSERT_TRUE(c.code == 0 || c.code == 1) << c.err;
  const std::string md = slurp(d / "c" / "benchmark.md");
  EXPECT_NE(md.find("| grid | smc | `sensing.delay_s` at `sensing.counts_per_rev` = 4096 |"), std::string::npos) << md;
  fs::remove_all(d);
}

TEST(SweepGrid, BadGridsAreNamedWithExit2) {
  const fs::path d = fresh_test_dir("sweep-grid");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"grid: {key: sensing.delay_s, values: [0]}", "campaign.sweep.grid.key: must differ from campaign.sweep.key"},
      {"grid: {key: sensing.counts_per_rev, values: []}", "campaign.sweep.grid.values: required"},
      {"grid: {key: sensing.counts_per_rev, values: [1], grid: {}}", "campaign.sweep.grid.grid: unknown key"},
      {"grid: [1]", "campaign.sweep.grid: must be a map"},
      {"grid: {key: \"uncertainty.mass_factor[0]\", values: [1, 2]}",
       "campaign.sweep.grid.key: uncertainty.mass_factor[0] is also a distribution"},
      {"grid: {key: sensing.counts_per_rev, values: [-1]}", "campaign.sweep (sensing.counts_per_rev = -1)"},
      {"grid: {key: sim.dt_s, values: [0.001, -1]}", "campaign.sweep.values[0], grid.values[1]: "},
  };
  for (const auto& [grid, want] : cases) {
    write_text(d / "bad.yaml",
               "name: bad\ncampaign:\n  runs: 2\n  seed: 1\n  sweep: {key: sensing.delay_s, values: [0], " + grid +
                   "}\n" + kBody);
    const auto r = run_cli({"mc", (d / "bad.yaml").string(), "--out", (d / "out").string()});
    EXPECT_EQ(r.code, 2) << grid << "\n" << r.err;
    EXPECT_NE(r.err.find(want), std::string::npos) << grid << "\n" << r.err;
    EXPECT_FALSE(fs::exists(d / "out")) << grid;
  }
  fs::remove_all(d);
}

}  // namespace

// `biped reproduce` prints, beside Table 2, the equal-bandwidth row: CTC at the
// classical SMC's boundary-layer gains on the same plant. On the paper's plant it
// is within 10 % of classical SMC on every joint (the SMC-vs-CTC gap of Table 2
// is the gains), and it is printed only: the files are the paper's experiment.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "biped/control/hybrid_smc.hpp"
#include "cli_support.hpp"

namespace fs = std::filesystem;
using biped::test_support::fresh_test_dir;
using biped::test_support::run_cli;

namespace {
// The four numbers after `label` at the start of a line of `text`.
std::vector<double> row_of(const std::string& text, const std::string& label) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(label + " ", 0) != 0) continue;
    std::istringstream l(line.substr(label.size()));
    std::vector<double> v(4);
    for (double& x : v) l >> x;
    return v;
  }
  return {};
}
}  // namespace

TEST(CliReproduce, PrintsTheEqualBandwidthCtcBesideTable2) {
  const fs::path dir = fresh_test_dir("reproduce-matched");
  const auto r = run_cli({"reproduce", "--no-plots", "--out", dir.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto smc = row_of(r.out, "smc"), matched = row_of(r.out, "ctc_matched"), ctc = row_of(r.out, "ctc");
  ASSERT_EQ(matched.size(), 4u) << r.out;
  ASSERT_EQ(smc.size(), 4u) << r.out;
  for (int l = 0; l < 4; ++l) {
    EXPECT_LT(std::abs(matched[l] - smc[l]), 0.1 * smc[l]) << "joint " << l + 1 << "\n" << r.out;
    EXPECT_LT(matched[l], 0.01 * ctc[l]) << "joint " << l + 1;
  }
  EXPECT_NE(r.out.find("Kp 1000010, Kd 2500, Ki 20000"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "ctc_matched.csv"));
  fs::remove_all(dir);
}

TEST(CliReproduce, BoundaryLayerEquivalentGains) {
  biped::SmcParams p = biped::SmcParams::classical();
  p.lambda1 = biped::Vec4(500, 400, 300, 200);
  p.k = biped::Vec4(200, 100, 50, 25);
  p.phi = 0.1;
  const biped::CtcParams c = biped::boundary_layer_equivalent_ctc(p);
  for (int l = 0; l < 4; ++l) {
    const double kphi = p.k[l] / p.phi;
    EXPECT_DOUBLE_EQ(c.kd[l], p.lambda1[l] + kphi);
    EXPECT_DOUBLE_EQ(c.kp[l], p.lambda2[l] + p.lambda1[l] * kphi);
    EXPECT_DOUBLE_EQ(c.ki[l], p.lambda2[l] * kphi);
  }
}

// The swing foot's dip below the ground is a contact finding beside the stance
// verdict: the paper's CTC goes 2.58 mm below (more than the 1 mm tolerance),
// the sliding-mode controllers stay clear; the tolerance is a key.
TEST(CliReproduce, SwingFootPenetrationIsReported) {
  const fs::path dir = fresh_test_dir("reproduce-swing");
  const auto r = run_cli({"reproduce", "--no-plots", "--out", dir.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("ctc: contact valid"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("swing foot: BELOW THE GROUND by 2.58 mm"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("smc: contact valid"), std::string::npos);
  const std::string summary = biped::test_support::slurp(dir / "summary.json");
  EXPECT_NE(summary.find("\"swing_foot_clear\": false"), std::string::npos);
  EXPECT_NE(summary.find("\"swing_foot_clear\": true"), std::string::npos);
  // A tolerance above the dip: clear.
  const fs::path f = dir / "loose.yaml";
  std::ofstream(f) << "controllers: [{kind: ctc}]\nsim: {contact: {swing_foot_tolerance_m: 0.003}}\n";
  const auto loose = run_cli({"run", f.string(), "--no-plots", "--out", (dir / "loose").string()});
  ASSERT_EQ(loose.code, 0) << loose.err;
  EXPECT_NE(loose.out.find("swing foot: clear of the ground (lowest point -2.58 mm, tolerance 3 mm)"),
            std::string::npos)
      << loose.out;
  fs::remove_all(dir);
}

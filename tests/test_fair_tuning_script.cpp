// scripts/fair_tuning.sh end to end, shrunk (budget 32, NSGA-II 40, validation
// 2000 robots): a Ctrl-C during its validation campaign stops the script with
// the campaign's exit code and no table (it used to swallow exit 130, print the
// out-of-sample table of the rows on disk and exit 0); the next run resumes the
// validation and prints the table of the finished campaign, its heading taken
// from the tuning's own summary.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "biped/io/process.hpp"
#include "cli_support.hpp"

namespace fs = std::filesystem;
using namespace biped::test_support;

namespace {

biped::io::ProcessResult run_script(const fs::path& biped, const fs::path& out) {
  return biped::io::run_process(
      {"env", "BIPED=" + biped.string(), "FAIR_BUDGET=32", "FAIR_NSGA2_BUDGET=40", "FAIR_VALIDATION_RUNS=2000", "bash",
       std::string(BIPED_SOURCE_DIR) + "/scripts/fair_tuning.sh", out.string()},
      biped::io::ProcessOptions{});
}

}  // namespace

TEST(FairTuningScript, AnInterruptedValidationStopsTheScriptAndTheNextRunResumesIt) {
  const fs::path dir = fresh_test_dir("fair-tuning");
  // biped, but `biped mc` gets a SIGINT once its first rows are on disk (a Ctrl-C at the terminal).
  const fs::path wrapper = dir / "biped_interrupting_mc";
  std::ofstream(wrapper)
      << "#!/usr/bin/env bash\n"
         "if [ \"$1\" != mc ]; then exec '" BIPED_CLI
         "' \"$@\"; fi\n"
         "'" BIPED_CLI
         "' \"$@\" & pid=$!\n"
         "out=\"${@: -2:1}\"\n"  // ... --out DIR --no-plots
         "for i in $(seq 1 600); do\n"
         "  [ \"$(wc -l < \"$out/samples.partial.csv\" 2>/dev/null || echo 0)\" -ge 3 ] && break; sleep 0.01\n"
         "done\n"
         "kill -INT $pid; wait $pid\n";
  fs::permissions(wrapper, fs::perms::owner_all);
  const fs::path out = dir / "out";

  const auto stopped = run_script(wrapper, out);
  EXPECT_EQ(stopped.exit_code, 130) << stopped.output;
  EXPECT_NE(stopped.output.find("the validation campaign stopped (biped mc exit 130)"), std::string::npos)
      << stopped.output;
  EXPECT_FALSE(fs::exists(out / "tables.md"));

  const auto resumed = run_script(BIPED_CLI, out);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  const std::string tables = slurp(out / "tables.md");
  EXPECT_NE(tables.find("## PSO, budget 32 (32 evaluations), p95 of max error over the 32 robots"), std::string::npos)
      << tables;
  EXPECT_NE(tables.find("## Every seed's gains on the same 2000 new robots (campaign seed 2): robots lost"),
            std::string::npos)
      << tables;
  EXPECT_NE(tables.find("/2000 ("), std::string::npos) << tables;
  fs::remove_all(dir);
}

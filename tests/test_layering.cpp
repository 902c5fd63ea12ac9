// The module layering of src/modules.txt, checked over every header and
// source of the library: a file of module M includes "biped/X/..." only for an
// X that M may use (itself, its listed uses, and theirs). The build enforces
// the same lines for what each module's sources reach (src/CMakeLists.txt:
// include views); this test also covers headers that no source of their own
// module includes, and every folder of include/biped/ and src/ must be a
// listed module.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {
namespace fs = std::filesystem;

using Layers = std::map<std::string, std::set<std::string>>;  // module -> what it may include

// Parses "module: use use ..." lines (lowest first; '#' comments) into each
// module's visible set. Throws on a use of a module not listed above it.
Layers read_layers(std::istream& in) {
  Layers visible;
  const std::regex line_re(R"(^([a-z_]+):(.*)$)");
  std::string line;
  while (std::getline(in, line)) {
    std::smatch m;
    if (!std::regex_match(line, m, line_re)) continue;
    std::set<std::string> v{m[1]};
    std::istringstream uses(m[2].str());
    for (std::string u; uses >> u;) {
      const auto it = visible.find(u);
      if (it == visible.end()) throw std::runtime_error(m[1].str() + " uses " + u + ", not listed above it");
      v.insert(it->second.begin(), it->second.end());
    }
    visible[m[1]] = std::move(v);
  }
  return visible;
}

// Every wrong-way include under root (include/biped/<m>/, src/<m>/) as
// "file:line: includes biped/X/ (module M may use ...)", and every folder that
// is not a listed module.
std::vector<std::string> layering_problems(const fs::path& root, const Layers& layers) {
  std::vector<std::string> problems;
  const std::regex include_re(R"(^\s*#\s*include\s*[<"]biped/([a-z_]+)/)");
  for (const fs::path base : {root / "include/biped", root / "src"}) {
    for (const auto& dir : fs::directory_iterator(base)) {
      if (!dir.is_directory()) continue;
      const std::string module = dir.path().filename().string();
      const auto allowed = layers.find(module);
      if (allowed == layers.end()) {
        problems.push_back(dir.path().string() + ": folder is not a module of src/modules.txt");
        continue;
      }
      for (const auto& f : fs::recursive_directory_iterator(dir.path())) {
        if (!f.is_regular_file()) continue;
        std::ifstream in(f.path());
        std::string line;
        for (int n = 1; std::getline(in, line); ++n) {
          std::smatch m;
          if (std::regex_search(line, m, include_re) && !allowed->second.count(m[1])) {
            std::string may;
            for (const auto& a : allowed->second) may += " " + a;
            problems.push_back(fs::relative(f.path(), root).string() + ":" + std::to_string(n) + ": includes biped/" +
                               m[1].str() + "/ (module " + module + " may use:" + may + ")");
          }
        }
      }
    }
  }
  return problems;
}

Layers project_layers() {
  std::ifstream in(std::string(BIPED_SOURCE_DIR) + "/src/modules.txt");
  EXPECT_TRUE(in.good()) << "src/modules.txt";
  return read_layers(in);
}

TEST(Layering, EveryIncludeFollowsTheModuleGraph) {
  const Layers layers = project_layers();
  ASSERT_GE(layers.size(), 9u);
  std::string all;
  for (const auto& p : layering_problems(BIPED_SOURCE_DIR, layers)) all += p + "\n";
  EXPECT_EQ(all, "");
}

TEST(Layering, TheGraphPointsOneWay) {
  const Layers layers = project_layers();
  // Lowest and highest ends, as README.md (Layout) draws them.
  EXPECT_EQ(layers.at("numerics"), std::set<std::string>{"numerics"});
  EXPECT_FALSE(layers.at("model").count("control"));
  EXPECT_FALSE(layers.at("control").count("sim"));
  EXPECT_FALSE(layers.at("sim").count("scenario"));
  EXPECT_FALSE(layers.at("io").count("model"));
  EXPECT_TRUE(layers.at("campaign").count("sim"));
  // A use of a module listed later (a cycle) is refused.
  std::istringstream cyclic("a: b\nb: a\n");
  EXPECT_THROW(read_layers(cyclic), std::runtime_error);
}

// The checker finds a wrong-way include and an unlisted folder (so the test above can fail).
TEST(Layering, CheckerFindsAWrongWayInclude) {
  const fs::path root = fs::temp_directory_path() / ("biped_layering_" + std::to_string(::getpid()));
  fs::remove_all(root);
  // Paths built from parts: these files exist only in the temporary tree.
  const fs::path inc = root / "include" / "biped", src = root / "src";
  fs::create_directories(inc / "low");
  fs::create_directories(inc / "high");
  fs::create_directories(src / "low");
  fs::create_directories(src / "stray");
  std::ofstream(inc / "high" / "h.hpp") << "#include \"biped/low/l.hpp\"\n";
  std::ofstream(src / "low" / "l.cpp") << "#include <vector>\n\n  #include \"biped/high/h.hpp\"\n";
  std::istringstream lines("low:\nhigh: low\n");
  const auto problems = layering_problems(root, read_layers(lines));
  fs::remove_all(root);
  ASSERT_EQ(problems.size(), 2u);
  std::string all = problems[0] + "\n" + problems[1];
  const std::string wrong_way =
      (fs::path("src") / "low" / "l.cpp").string() + ":3: includes biped/high/ (module low may use: low)";
  EXPECT_NE(all.find(wrong_way), std::string::npos) << all;
  EXPECT_NE(all.find("stray: folder is not a module"), std::string::npos) << all;
}

}  // namespace

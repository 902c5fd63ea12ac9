// A fresh clone stands alone: no document, comment or scenario names a file
// that is not in the tree or a path that leads out of it.
//
// Scanned: README.md, docs/, and every source, header, test, scenario, CMake
// and script file of the tree (build/ and out/ are outputs, not sources).
// Three kinds of reference are checked:
//  - markdown links and images `](target)` in .md files, relative to the file:
//    the target must exist and stay inside the tree (web links and anchors
//    within the page are not files);
//  - file names written from the tree's root (docs/MODEL.md, src/sim/closed_loop.cpp,
//    include/biped/model/relative.hpp, tests/support.hpp and the other top-level
//    folders), and module paths, `model/relative.hpp` for include/biped/ or
//    `sim/closed_loop.cpp` for src/: they must exist (a name with a wildcard,
//    `tests/test_*.cpp`, is a pattern, not a file);
//  - any path starting with `../`: it must not climb out of the tree from the
//    file that writes it, nor, in markdown prose, from the root (a run's output
//    folder may hold `../samples.csv`, so inside the tree such a path need not
//    exist).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const fs::path kRoot = fs::weakly_canonical(BIPED_SOURCE_DIR);

// Top-level folders whose names start a reference written from the root.
const std::set<std::string> kTopFolders = {"apps",      "bench",   "docs", "fuzz",  "include",
                                           "scenarios", "scripts", "src",  "tests", "tools"};
// Library modules, for references relative to include/biped/ or src/.
const std::set<std::string> kModules = {"model", "plant", "gait", "control", "sim", "walk", "campaign", "io"};
// Named but not shipped: the folder of fuzzer crash inputs is created by the
// first crash found, and everything that reads it checks that it exists.
const std::set<std::string> kOptional = {"fuzz/regressions"};

// A test's deliberately missing file says so in its name.
bool names_a_deliberate_miss(const std::string& ref) {
  for (const char* word : {"does_not_exist", "no_such", "nonexistent"})
    if (ref.find(word) != std::string::npos) return true;
  return false;
}

bool is_text_source(const fs::path& p) {
  static const std::set<std::string> ext = {".md", ".hpp", ".cpp", ".h", ".yaml", ".yml", ".txt", ".sh", ".json"};
  const std::string name = p.filename().string();
  return ext.count(p.extension().string()) > 0 || name == "Makefile" || p.parent_path().filename() == ".ci";
}

// Every scanned file under `root`, skipping outputs and version control.
std::vector<fs::path> scanned_files(const fs::path& root) {
  std::vector<fs::path> out;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    const std::string name = it->path().filename().string();
    if (it->is_directory()) {
      const bool skip = it.depth() == 0 && (name == "build" || name == "out" || (name[0] == '.' && name != ".ci"));
      if (skip) it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file() && is_text_source(it->path())) out.push_back(it->path());
  }
  return out;
}

bool inside(const fs::path& root, const fs::path& p) {
  const fs::path rel = fs::weakly_canonical(p).lexically_relative(root);
  return !rel.empty() && *rel.begin() != "..";
}

// A reference token ends before these (trailing punctuation of the sentence).
std::string trim_token(std::string t) {
  while (!t.empty() && std::string(".,;:)'`\"").find(t.back()) != std::string::npos) t.pop_back();
  return t;
}

struct Finding {
  std::string where;  // file:line, relative to the root
  std::string what;
};

// The problems of one file's text; `file` is where the text lives under `root`.
std::vector<Finding> check_text(const fs::path& root, const fs::path& file, const std::string& text) {
  static const std::regex md_link(R"(\]\(([^)\s]+)(\s+"[^"]*")?\))");
  // A path token: not preceded by a path character, so build/release/tests/biped_tests
  // or "biped/model/model.hpp" is not read from its inner tests/ or model/.
  static const std::regex rooted(R"((^|[^A-Za-z0-9_./-])([A-Za-z_]+)/([A-Za-z0-9_./+-]*))");
  static const std::regex up(R"((^|[^A-Za-z0-9_./-])(\.\./[A-Za-z0-9_./+-]*))");
  std::vector<Finding> out;
  const bool markdown = file.extension() == ".md";
  const fs::path dir = file.parent_path();
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const std::string where = fs::relative(file, root).string() + ":" + std::to_string(n);
    if (markdown) {
      for (std::sregex_iterator m(line.begin(), line.end(), md_link), e; m != e; ++m) {
        std::string target = (*m)[1].str();
        if (target.find("://") != std::string::npos || target.rfind("mailto:", 0) == 0 || target[0] == '#') continue;
        target = target.substr(0, target.find('#'));
        const fs::path p = dir / target;
        if (!inside(root, p))
          out.push_back({where, "link '" + target + "' leads outside the repository"});
        else if (!fs::exists(p))
          out.push_back({where, "link '" + target + "' names a file that does not exist"});
      }
      line = std::regex_replace(line, md_link, "]()");  // checked as links, not again as text
    }
    for (std::sregex_iterator m(line.begin(), line.end(), up), e; m != e; ++m) {
      const std::string ref = trim_token((*m)[2].str());
      // Prose is read from the file's folder or from the root (README style):
      // out of the tree either way is out.
      const bool escapes = !inside(root, dir / ref) || (markdown && !inside(root, root / ref));
      if (escapes) out.push_back({where, "'" + ref + "' leads outside the repository"});
    }
    for (std::sregex_iterator m(line.begin(), line.end(), rooted), e; m != e; ++m) {
      const std::string head = (*m)[2].str();
      const std::string rest = trim_token((*m)[3].str());
      const auto after = static_cast<std::size_t>(m->position(0) + m->length(0));
      const bool pattern = (after < line.size() && std::string("*{<").find(line[after]) != std::string::npos) ||
                           rest.find_first_of("*{<") != std::string::npos;
      if (pattern) continue;
      fs::path p;
      if (kTopFolders.count(head)) {
        p = root / head / rest;
      } else if (kModules.count(head) && rest.find('/') == std::string::npos &&
                 (rest.ends_with(".hpp") || rest.ends_with(".cpp"))) {
        p = rest.ends_with(".hpp") ? root / "include" / "biped" / head / rest : root / "src" / head / rest;
      } else {
        continue;
      }
      const std::string ref = head + "/" + rest;
      std::string folder = ref;
      while (folder.back() == '/') folder.pop_back();
      if (!fs::exists(p) && !kOptional.count(folder) && !names_a_deliberate_miss(ref))
        out.push_back({where, "'" + ref + "' names a file that does not exist"});
    }
  }
  return out;
}

std::string read_all(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

std::string describe(const std::vector<Finding>& fs) {
  std::string s;
  for (const auto& f : fs) s += "\n  " + f.where + ": " + f.what;
  return s;
}

TEST(DocsLinks, EveryReferenceInTheTreeNamesAFileInTheTree) {
  const auto files = scanned_files(kRoot);
  ASSERT_GT(files.size(), 100u) << "the scan found too few files under " << kRoot;
  std::vector<Finding> all;
  for (const auto& f : files) {
    const auto found = check_text(kRoot, f, read_all(f));
    all.insert(all.end(), found.begin(), found.end());
  }
  EXPECT_TRUE(all.empty()) << all.size() << " reference(s) to fix:" << describe(all);
}

// The checker itself: each kind of bad reference is found, good ones are not.
// (The bad names are built from pieces so that this file does not hold them.)
TEST(DocsLinks, CheckerFindsEachKindOfBadReference) {
  const fs::path readme = kRoot / "README.md";
  const std::string up = "..";
  const std::string outside_link = "see [the spec](" + up + "/shared/docs/MODEL.md)\n";
  const std::string outside_text = "the paper is in `" + up + "/shared/seed/`\n";
  const std::string missing_link = "[x](docs/" + std::string("NO_SUCH.md") + ")\n";
  const std::string missing_rooted = "see docs/" + std::string("CONTROLLERS.md") + ".\n";
  const std::string missing_module = "(src/control/" + std::string("fast_exp.cpp") + ")\n";
  const std::string missing_header = "`control/" + std::string("nope.hpp") + "`\n";
  for (const std::string& bad :
       {outside_link, outside_text, missing_link, missing_rooted, missing_module, missing_header}) {
    EXPECT_EQ(check_text(kRoot, readme, bad).size(), 1u) << bad;
  }
  const std::string good =
      "[MODEL.md](docs/MODEL.md) and ![fig](docs/img/fig5_tracking.png), [web](https://example.org/a/b), "
      "[top](#layout); docs/MODEL.md §6, src/numerics/fast_math.cpp, `model/relative.hpp`, tests/test_*.cpp, "
      "include/biped/{model,plant}/, build/release/tests/biped_tests, \"biped/model/model.hpp\"\n";
  EXPECT_TRUE(check_text(kRoot, readme, good).empty()) << describe(check_text(kRoot, readme, good));
  // `../` inside the tree is allowed without existing (a run folder's ../samples.csv).
  EXPECT_TRUE(check_text(kRoot, kRoot / "src" / "io" / "figures.cpp", "'" + up + "/samples.csv'\n").empty());
  // Prose in docs/ that climbs out of the tree from the root is caught too.
  EXPECT_EQ(check_text(kRoot, kRoot / "docs" / "RESULTS.md", "`" + up + "/shared/docs/MODEL.md`\n").size(), 1u);
  // A markdown link is resolved from its file's folder.
  EXPECT_TRUE(check_text(kRoot, kRoot / "docs" / "RESULTS.md", "[m](MODEL.md)\n").empty());
  EXPECT_EQ(check_text(kRoot, kRoot / "docs" / "RESULTS.md", "[m](docs/MODEL.md)\n").size(), 1u);
}

}  // namespace

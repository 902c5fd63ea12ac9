// The documented examples are the contract: every `biped ...` command in the
// fenced sh blocks of docs/SCENARIO.md and docs/MONTE_CARLO.md runs and exits 0,
// and every fenced yaml block loads (a campaign block with the campaign loader,
// any other with the scenario loader). The commands run in a scratch folder
// holding the shipped scenarios; Monte Carlo runs are cut to a few samples and
// figures skipped (neither changes what is parsed).
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "biped/campaign/campaign.hpp"
#include "biped/io/process.hpp"
#include "biped/scenario/scenario_yaml.hpp"

namespace fs = std::filesystem;
using namespace biped;

namespace {

const fs::path kSource = BIPED_SOURCE_DIR;

struct Block {
  std::string lang, text;
};

std::vector<Block> fenced_blocks(const fs::path& md) {
  std::ifstream in(md);
  std::vector<Block> out;
  std::string line;
  Block* cur = nullptr;
  while (std::getline(in, line)) {
    // A fence may be indented (inside a list item); the block's lines keep their indentation.
    const std::string trimmed = line.substr(std::min(line.size(), line.find_first_not_of(' ')));
    if (trimmed.rfind("```", 0) == 0) {
      if (cur) {
        cur = nullptr;
      } else {
        out.push_back({trimmed.substr(3), ""});
        cur = &out.back();
      }
      continue;
    }
    if (cur) cur->text += line + "\n";
  }
  return out;
}

// Shell-like words: spaces separate, '...' quotes, '#' starts a comment.
std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> w;
  std::string cur;
  bool quoted = false, any = false;
  for (char c : line) {
    if (quoted) {
      if (c == '\'')
        quoted = false;
      else
        cur += c;
    } else if (c == '\'') {
      quoted = any = true;
    } else if (c == '#' && cur.empty() && !any) {
      break;
    } else if (c == ' ') {
      if (any || !cur.empty()) w.push_back(cur);
      cur.clear();
      any = false;
    } else {
      cur += c;
      any = true;
    }
  }
  if (any || !cur.empty()) w.push_back(cur);
  return w;
}

// `dir/x*y` -> the sorted matches (relative to cwd); no '*': the word itself.
std::vector<std::string> glob(const std::string& word, const fs::path& cwd) {
  const auto star = word.find('*');
  if (star == std::string::npos) return {word};
  const fs::path rel(word);
  std::string rx;
  for (const char c : rel.filename().string()) {
    if (c == '*')
      rx += ".*";
    else if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')
      rx += c;
    else
      rx += std::string("\\") + c;
  }
  const std::regex re(rx);
  std::vector<std::string> out;
  if (fs::is_directory(cwd / rel.parent_path()))
    for (const auto& e : fs::directory_iterator(cwd / rel.parent_path()))
      if (std::regex_match(e.path().filename().string(), re))
        out.push_back((rel.parent_path() / e.path().filename()).string());
  std::sort(out.begin(), out.end());
  return out;
}

// The `biped ...` commands of a sh block (continuation lines joined), except
// those that need a shell (variables) or a scheduler.
std::vector<std::string> commands(const std::string& block) {
  std::vector<std::string> out;
  std::istringstream in(block);
  std::string line, joined;
  while (std::getline(in, line)) {
    joined += line.substr(std::min(line.size(), line.find_first_not_of(' ')));
    if (!joined.empty() && joined.back() == '\\') {
      joined.pop_back();
      continue;
    }
    if (joined.rfind("biped ", 0) == 0 && joined.find('$') == std::string::npos) out.push_back(joined);
    joined.clear();
  }
  return out;
}

class LoaderDocs : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("biped_docs_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fs::create_directory_symlink(kSource / "scenarios", dir_ / "scenarios");
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs one documented command (mc cut to 8 samples, no figures).
  void run(const std::string& command) {
    std::vector<std::string> args{BIPED_CLI};
    const auto w = words(command);
    bool has_runs = false;
    for (std::size_t i = 1; i < w.size(); ++i) {
      if (w[i - 1] == "--runs") {
        args.push_back("8");
        has_runs = true;
        continue;
      }
      for (const auto& g : glob(w[i], dir_)) args.push_back(g);
    }
    const std::string sub = w.size() > 1 ? w[1] : "";
    // --sample K reruns one sample and --resume takes its settings from the folder: neither takes --runs.
    const bool one_or_resume =
        std::find(w.begin(), w.end(), "--sample") != w.end() || std::find(w.begin(), w.end(), "--resume") != w.end();
    if (sub == "mc" && !has_runs && !one_or_resume) args.insert(args.end(), {"--runs", "8"});
    if (sub == "mc" || sub == "mc-merge" || sub == "run") args.push_back("--no-plots");
    if (sub == "mc-merge") make_missing_shards(args);
    const auto r = io::run_process(args, dir_);
    // A walking campaign's robots may fall (what it measures): exit 1 once it has written its results.
    if (command.find("walk_mc.yaml") != std::string::npos && r.exit_code == 1)
      EXPECT_NE(r.output.find("wrote "), std::string::npos) << command << "\n" << r.output;
    else
      EXPECT_EQ(r.exit_code, 0) << command << "\n" << r.output;
  }

  // `mc-merge out/mc/0 out/mc/1 ...` after the doc ran only shard 0: run the others as it ran shard 0.
  void make_missing_shards(const std::vector<std::string>& args) {
    for (std::size_t i = 2; i < args.size() && args[i].rfind("--", 0) != 0; ++i) {
      if (fs::exists(dir_ / args[i])) continue;
      const std::string k = fs::path(args[i]).filename().string();
      ASSERT_FALSE(last_shard_.empty()) << "mc-merge of " << args[i] << " without a shard command before it";
      std::vector<std::string> shard = last_shard_;
      for (std::size_t j = 1; j < shard.size(); ++j) {
        if (shard[j - 1] == "--shard") shard[j] = k + shard[j].substr(shard[j].find('/'));
        if (shard[j - 1] == "--out") shard[j] = args[i];
      }
      const auto r = io::run_process(shard, dir_);
      ASSERT_EQ(r.exit_code, 0) << r.output;
    }
  }

  fs::path dir_;
  std::vector<std::string> last_shard_;
};

void check_yaml_block(const std::string& text, const std::string& where) {
  SCOPED_TRACE(where + ":\n" + text);
  const YAML::Node root = io::parse_yaml_text(text, where);
  if (root.IsMap() && root["campaign"]) {
    EXPECT_NO_THROW((void)campaign::campaign_from_yaml(root, where));
  } else {
    EXPECT_NO_THROW((void)io::scenario_from_yaml(root, where));
  }
}

}  // namespace

TEST_F(LoaderDocs, CommandsRun) {
  std::size_t n = 0;
  for (const char* doc : {"docs/SCENARIO.md", "docs/MONTE_CARLO.md"}) {
    for (const auto& b : fenced_blocks(kSource / doc)) {
      if (b.lang != "sh") continue;
      for (const auto& c : commands(b.text)) {
        SCOPED_TRACE(std::string(doc) + ": " + c);
        const auto w = words(c);
        // A glob over outputs of commands the test does not run (a scheduler's shards) matches nothing.
        bool empty_glob = false;
        for (const auto& x : w) empty_glob = empty_glob || (x.find('*') != std::string::npos && glob(x, dir_).empty());
        if (empty_glob) continue;
        if (std::find(w.begin(), w.end(), "--shard") != w.end()) {
          last_shard_ = {BIPED_CLI};
          for (std::size_t i = 1; i < w.size(); ++i) last_shard_.push_back(w[i]);
          last_shard_.insert(last_shard_.end(), {"--runs", "8", "--no-plots"});
        }
        run(c);
        ++n;
      }
    }
  }
  EXPECT_GE(n, 8u);  // 4 in SCENARIO.md, 5 in MONTE_CARLO.md's first block
}

TEST(LoaderDocsYaml, SnippetsLoad) {
  std::size_t n = 0;
  for (const char* doc : {"docs/SCENARIO.md", "docs/MONTE_CARLO.md"})
    for (const auto& b : fenced_blocks(kSource / doc))
      if (b.lang == "yaml") {
        check_yaml_block(b.text, doc);
        ++n;
      }
  EXPECT_GE(n, 2u);
}

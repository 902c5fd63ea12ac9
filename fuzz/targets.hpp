#pragma once
// The contract of every input the project reads, one function per format,
// shared by the libFuzzer targets (fuzz_*.cpp: abort on a violation) and the
// regression replay test (tests/test_loader_fuzz.cpp: the same functions on
// fuzz/regressions/<target>/*, in the normal Release suite).
//
// Each check takes the raw bytes, feeds them through the same entry point the
// CLI uses (bounds included), and returns "" when the loader either accepted
// the input (and what it accepted round-trips) or rejected it with its own
// error type; anything else is returned as a description. An exception of any
// other type escapes (the fuzzer reports it, the test fails on it).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "biped/campaign/campaign.hpp"
#include "biped/campaign/shard_summary.hpp"
#include "biped/scenario/scenario_yaml.hpp"
#include "biped/scenario/walk_scenario.hpp"

namespace biped::fuzz {

// Inputs larger than this are not interesting (the file bound is 1 MiB; the
// loaders' behaviour is the same, only slower to fuzz).
inline constexpr std::size_t kMaxFuzzInput = 64 * 1024;

inline std::string bytes(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Single-step scenario tree: load, and a loaded scenario survives the resolved-YAML round trip.
inline std::string check_scenario_tree(const YAML::Node& root) {
  try {
    const Scenario sc = io::scenario_from_yaml(root, "<fuzz>");
    const std::string once = io::scenario_to_yaml_text(sc);
    const Scenario again = io::scenario_from_yaml(io::parse_yaml_text(once, "<resolved>"), "<resolved>");
    if (io::scenario_to_yaml_text(again) != once) return "round trip changed the scenario:\n" + once;
  } catch (const io::ScenarioError&) {
  }
  return "";
}

inline std::string check_scenario(const std::string& text) {
  try {
    return check_scenario_tree(io::parse_yaml_text(text, "<fuzz>"));
  } catch (const io::ScenarioError&) {
  }
  return "";
}

// --set: first line = the assignment, the rest = the scenario (empty: a built-in one).
inline std::string check_override(const std::string& text) {
  static const char* const kBase = R"(
name: paper
uncertainty: {mass_factor: [2, 2, 1, 2, 2], disturbance: none}
sim: {mode: continuous, torque_limit: .inf}
controllers:
  - {name: ctc, kind: ctc, ctc: {kp: 1000, kd: 500}}
  - {name: smc, kind: smc, smc: {phi: 0.1}}
  - {name: hybrid_smc, kind: hybrid_smc, smc: {wnn: {nodes: 4, seed: 1}}}
)";
  const auto nl = text.find('\n');
  const std::string assignment = text.substr(0, nl);
  const std::string rest = nl == std::string::npos ? "" : text.substr(nl + 1);
  try {
    YAML::Node root = io::parse_yaml_text(rest.empty() ? std::string(kBase) : rest, "<fuzz>");
    io::apply_override(root, assignment);
    io::apply_override(root, assignment);  // twice: the second walks what the first created
    return check_scenario_tree(root);
  } catch (const io::ScenarioError&) {
  }
  return "";
}

// Walking scenario: load, and the resolved text loads back to the same text.
inline std::string check_walk(const std::string& text) {
  try {
    const WalkScenario sc = walk_scenario_from_yaml(io::parse_yaml_text(text, "<fuzz>"), "<fuzz>");
    const std::string once = walk_scenario_to_yaml_text(sc);
    const WalkScenario again = walk_scenario_from_yaml(io::parse_yaml_text(once, "<resolved>"), "<resolved>");
    if (walk_scenario_to_yaml_text(again) != once) return "walk round trip changed the scenario:\n" + once;
  } catch (const io::ScenarioError&) {
  }
  return "";
}

// Campaign: load (distributions, sample 0), then a second sample, which may be invalid.
inline std::string check_campaign(const std::string& text) {
  campaign::Campaign c;
  try {
    c = campaign::campaign_from_yaml(io::parse_yaml_text(text, "<fuzz>"), "<fuzz>");
  } catch (const io::ScenarioError&) {  // CampaignError included
    return "";
  }
  // samples.csv's value columns: the swept key's (a sweep), its grid's, and each distribution's.
  const std::size_t columns = c.dists.size() + (c.sweep.active() ? 1 : 0) + (c.sweep.grid() ? 1 : 0);
  if (campaign::value_paths(c).size() != columns) return "value paths differ from the sweep and distributions";
  try {
    std::vector<campaign::SampledValue> values;
    if (c.walking)
      (void)campaign::sample_walk_scenario(c, 1, &values);
    else
      (void)campaign::sample_scenario(c, 1, &values);
    if (values.size() != columns) return "sample 1 drew a different number of values than value paths";
  } catch (const std::invalid_argument&) {
  }
  return "";
}

// mc-merge inputs. First byte 'j': the rest is a shard's summary.json; otherwise
// the rest is its samples.csv, which must read back to the same text once written.
inline std::string check_merge_inputs(const std::string& text) {
  if (text.empty()) return "";
  const std::string body = text.substr(1);
  if (text[0] == 'j') {
    try {
      (void)campaign::shard_summary_from_json(body, "<fuzz>");
    } catch (const std::invalid_argument&) {
    }
    return "";
  }
  const std::filesystem::path f =
      std::filesystem::temp_directory_path() / ("biped_fuzz_samples_" + std::to_string(::getpid()) + ".csv");
  auto read_text = [&](const std::string& csv, campaign::SamplesTable& t) {
    std::ofstream(f, std::ios::binary) << csv;
    try {
      t = campaign::read_samples_csv(f);
    } catch (const std::invalid_argument&) {  // a malformed file, reported with its line and column
      std::filesystem::remove(f);
      return false;
    } catch (const std::runtime_error&) {
      std::filesystem::remove(f);
      return false;
    }
    std::filesystem::remove(f);
    return true;
  };
  campaign::SamplesTable t;
  if (!read_text(body, t)) return "";
  // Writing normalises (quotes, line breaks in fields); from then on it is a fixed point.
  const std::string once = campaign::samples_csv(t.value_paths, t.controllers, t.rows, *t.metrics);
  campaign::SamplesTable t2;
  if (!read_text(once, t2)) return "samples.csv written from a table it read does not read back:\n" + once;
  const std::string twice = campaign::samples_csv(t2.value_paths, t2.controllers, t2.rows, *t2.metrics);
  campaign::SamplesTable t3;
  if (!read_text(twice, t3) || campaign::samples_csv(t3.value_paths, t3.controllers, t3.rows, *t3.metrics) != twice)
    return "samples.csv is not a fixed point of read + write:\n" + twice;
  return "";
}

// The libFuzzer entry point of every target: abort (a finding) on a broken contract.
inline int run_target(std::string (*check)(const std::string&), const std::uint8_t* data, std::size_t size) {
  if (size > kMaxFuzzInput) return 0;
  const std::string problem = check(bytes(data, size));
  if (!problem.empty()) {
    std::fprintf(stderr, "%s\n", problem.c_str());
    std::abort();
  }
  return 0;
}

// Every target, by the name of its folder in fuzz/regressions/ and of its binary (fuzz_<name>).
struct Target {
  const char* name;
  std::string (*check)(const std::string&);
};
inline constexpr Target kTargets[] = {{"scenario_yaml", check_scenario},
                                      {"apply_override", check_override},
                                      {"walk_scenario", check_walk},
                                      {"campaign", check_campaign},
                                      {"merge_inputs", check_merge_inputs}};

}  // namespace biped::fuzz

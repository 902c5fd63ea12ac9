// libFuzzer target: apply_override. Input: first line = the assignment
// ("path=value"), the rest = the scenario YAML (empty: scenarios/paper.yaml's
// shape, built in). apply_override may only throw ScenarioError; the tree it
// leaves must then load or be rejected with ScenarioError.
#include <cstdint>
#include <string>

#include "biped/io/scenario_yaml.hpp"

namespace {
const char* const kBase = R"(
name: paper
uncertainty: {mass_factor: [2, 2, 1, 2, 2], disturbance: none}
sim: {mode: continuous, torque_limit: .inf}
controllers:
  - {name: ctc, kind: ctc, ctc: {kp: 1000, kd: 500}}
  - {name: smc, kind: smc, smc: {phi: 0.1}}
  - {name: hybrid_smc, kind: hybrid_smc, smc: {wnn: {nodes: 4, seed: 1}}}
)";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 16 * 1024) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto nl = text.find('\n');
  const std::string assignment = text.substr(0, nl);
  const std::string rest = nl == std::string::npos ? "" : text.substr(nl + 1);
  YAML::Node root;
  try {
    root = YAML::Load(rest.empty() ? std::string(kBase) : rest);
  } catch (const YAML::Exception&) {
    return 0;
  }
  try {
    biped::io::apply_override(root, assignment);
    // Twice: the second walks what the first created.
    biped::io::apply_override(root, assignment);
  } catch (const biped::io::ScenarioError&) {
    return 0;
  }
  try {
    biped::io::scenario_from_yaml(root, "<fuzz>");
  } catch (const biped::io::ScenarioError&) {
  }
  return 0;
}

// libFuzzer target: any bytes -> YAML -> scenario_from_yaml. The loader must
// either return a valid Scenario or throw ScenarioError (never crash, hang,
// leak or throw anything else), and a Scenario it returns must survive the
// resolved-YAML round trip unchanged.
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <string>

#include "biped/io/scenario_yaml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 64 * 1024) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception&) {
    return 0;  // not YAML: the file loader reports these with file:line:column
  }
  try {
    const biped::Scenario sc = biped::io::scenario_from_yaml(root, "<fuzz>");
    const std::string once = biped::io::scenario_to_yaml_text(sc);
    const biped::Scenario again = biped::io::scenario_from_yaml(YAML::Load(once), "<resolved>");
    if (biped::io::scenario_to_yaml_text(again) != once) {
      std::fprintf(stderr, "round trip changed the scenario:\n%s\n", once.c_str());
      std::abort();
    }
  } catch (const biped::io::ScenarioError&) {
  }
  return 0;
}

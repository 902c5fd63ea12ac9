#pragma once
// The key tables of docs/SCENARIO.md, from describe() (schema/visitor.hpp):
// one markdown table per section (key, type, unit, default, check, meaning),
// the defaults being the values `body` visits.
#include <string>

#include "biped/schema/visitor.hpp"

namespace biped::schema {

std::string markdown(const Body& body);
// Every section of a scenario file, at the loader's defaults (`biped schema --section scenario`).
std::string scenario_markdown();
// The sections of a walking scenario that differ from a single-step scenario's
// (`biped schema --section walk`): its top level, gait, initial and walk keys.
std::string walk_markdown();

// A key of a section read by hand rather than through describe() (a campaign's
// campaign:, a tune file's tune:), for the same tables.
struct KeyDoc {
  std::string key, type, unit, def, check, doc;
};
// "### HEADING", the note, then the table of `keys`.
std::string key_table(const std::string& heading, const std::string& note, const std::vector<KeyDoc>& keys);

}  // namespace biped::schema

#pragma once
// One number set by its path, through describe() (schema/visitor.hpp): how a
// campaign applies a drawn value to the parsed scenario. The path is what the
// loader's messages print: keys joined by '.', list items as [i], links and
// other named rows by index or by name ("model.links.torso.mass_kg",
// "uncertainty.mass_factor[0]", "controllers[2].smc.k" for all four joints).
#include <string>

#include "biped/schema/visitor.hpp"

namespace biped::schema {

// Sets the number at `path` to `value`. Returns "" when set, else the problem
// as the reader would word it ("PATH: must be > 0, got -1"; "PATH: not a number
// key of the schema"). With `is_integer`, tells whether the key holds an integer
// (a count such as smc.wnn.nodes) rather than a real number.
std::string set_number(const Body& body, const std::string& path, double value, bool* is_integer = nullptr);

}  // namespace biped::schema

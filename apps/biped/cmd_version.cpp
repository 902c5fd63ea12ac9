// `biped --version`: what built this binary and which vector path it runs; the
// same fields as the `build` block of every summary.json (lanes: robots per step).
#include <iostream>

#include "biped/scenario/results.hpp"
#include "commands.hpp"

namespace biped::cli {

int print_version() {
  const auto b = io::build_info();
  std::cout << "biped " << b["version"].get<std::string>() << "\n";
  for (auto it = b.begin(); it != b.end(); ++it)
    if (it.key() != "version")
      std::cout << it.key() << ": " << (it.value().is_string() ? it.value().get<std::string>() : it.value().dump())
                << "\n";
  return kExitOk;
}

}  // namespace biped::cli

#include "biped/control/registry.hpp"

#include <deque>
#include <fmt/format.h>

namespace biped {

// The built-in kinds, one line each; each function is defined in its kind's file.
#define BIPED_BUILTIN_CONTROLLERS(X) \
  X(ctc_controller_type)             \
  X(smc_controller_type)             \
  X(hybrid_smc_controller_type)      \
  X(super_twisting_controller_type)  \
  X(adaptive_smc_controller_type)

#define BIPED_DECLARE(f) ControllerType f();
BIPED_BUILTIN_CONTROLLERS(BIPED_DECLARE)
#undef BIPED_DECLARE

namespace {

struct Registry {
  std::deque<ControllerType> types;  // a deque: pointers to its elements stay valid as it grows
  std::vector<const ControllerType*> order;
  void add(ControllerType t) {
    if (t.kind.empty() || t.params_key.empty() || !t.defaults.has_value() || !t.describe || !t.build)
      throw std::invalid_argument(
          fmt::format("controller type '{}': kind, params_key, defaults, describe and build "
                      "are required",
                      t.kind));
    for (const auto* o : order)
      if (o->kind == t.kind)
        throw std::invalid_argument(fmt::format("controller kind '{}' is already registered", t.kind));
    if (t.display_name.empty()) t.display_name = t.kind;
    if (t.style.colors.empty()) t.style.colors = {"#CC79A7", "#7F7F7F", "#B8860B", "#6A3D9A"};
    if (!t.problems) t.problems = [](const std::any&, const std::string&) { return std::vector<std::string>{}; };
    if (!t.observer_seed) t.observer_seed = [](const std::any&) { return std::optional<std::uint64_t>{}; };
    types.push_back(std::move(t));
    order.push_back(&types.back());
  }
};

Registry& registry() {
  static Registry r = [] {
    Registry x;
#define BIPED_ADD(f) x.add(f());
    BIPED_BUILTIN_CONTROLLERS(BIPED_ADD)
#undef BIPED_ADD
    return x;
  }();
  return r;
}

}  // namespace

const std::vector<const ControllerType*>& controller_types() { return registry().order; }

std::vector<std::string> controller_kinds() {
  std::vector<std::string> k;
  for (const auto* t : controller_types()) k.push_back(t->kind);
  return k;
}

const ControllerType* find_controller_type(const std::string& kind) {
  for (const auto* t : controller_types())
    if (t->kind == kind) return t;
  return nullptr;
}

const ControllerType& controller_type(const std::string& kind) {
  if (const auto* t = find_controller_type(kind)) return *t;
  std::string known;
  for (const auto& k : controller_kinds()) known += (known.empty() ? "" : ", ") + k;
  throw std::invalid_argument(fmt::format("unknown controller kind '{}' (known: {})", kind, known));
}

void register_controller_type(ControllerType t) { registry().add(std::move(t)); }

ControllerSpec ControllerSpec::of_kind(const std::string& kind, std::string name) {
  const ControllerType& t = controller_type(kind);
  ControllerSpec s;
  s.name = name.empty() ? t.kind : std::move(name);
  s.kind = t.kind;
  s.params = t.defaults;
  return s;
}

}  // namespace biped

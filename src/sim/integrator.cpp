#include "biped/sim/integrator.hpp"

namespace biped {

const char* to_string(Integrator i) {
  switch (i) {
    case Integrator::Rk4: return "rk4";
    case Integrator::CvodeBdf: return "cvode_bdf";
  }
  return "?";
}

bool integrator_from_string(const std::string& s, Integrator& out) {
  if (s == "rk4")
    out = Integrator::Rk4;
  else if (s == "cvode_bdf")
    out = Integrator::CvodeBdf;
  else
    return false;
  return true;
}

}  // namespace biped

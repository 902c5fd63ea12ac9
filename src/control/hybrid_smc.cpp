#include "biped/control/hybrid_smc.hpp"

#include "biped/control/laws.hpp"

#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

#include "biped/control/registry.hpp"

namespace biped {

namespace {
std::vector<std::string> wnn_input_names() {
  std::vector<std::string> names;
  for (int i = 0; i < kWnnSignalKinds; ++i) names.emplace_back(to_string(static_cast<WnnInput>(i)));
  return names;
}

// A pair out of order is reported on the key that was written (the max when both were).
void check_order(schema::Visitor& v, const char* lo_key, double lo, const char* hi_key, double hi) {
  if (!(lo > hi)) return;
  if (v.given(hi_key))
    v.problem(hi_key, fmt::format("must be >= {} = {}, got {}", lo_key, lo, v.as_written(hi_key, hi)));
  else
    v.problem(lo_key, fmt::format("must be <= {} = {}, got {}", hi_key, hi, v.as_written(lo_key, lo)));
}
}  // namespace

void describe(schema::Visitor& v, WnnParams& w) {
  const auto max_inputs = static_cast<std::size_t>(WnnParams::kMaxInputs);
  const auto names = wnn_input_names();
  const std::size_t before_inputs = v.problem_count();
  std::vector<std::string> in;
  for (auto x : w.inputs) in.emplace_back(to_string(x));
  v.choice_list({"inputs", "", "the signals each joint's network reads: e, de, q, dq, qd, dqd, ddqd, phase, q0, dq0"},
                in, 1, max_inputs, names, "WNN input");
  w.inputs.clear();
  for (const auto& x : in) {
    WnnInput i{};
    if (wnn_input_from_string(x, i)) w.inputs.push_back(i);
  }
  v.number_list(
      {"input_scale", "", "each input is divided by its scale (one per input; give it whenever inputs changes)"},
      w.input_scale, max_inputs, io::yaml::above(0.0));
  if (v.reading() && v.problem_count() == before_inputs && w.input_scale.size() != w.inputs.size())
    v.problem(v.given("input_scale") ? "input_scale" : "inputs",
              fmt::format("need one scale per input ({} input{}, {} scale{}); give input_scale whenever inputs changes",
                          w.inputs.size(), w.inputs.size() == 1 ? "" : "s", w.input_scale.size(),
                          w.input_scale.size() == 1 ? "" : "s"));
  v.integer({"nodes", "", "wavelet nodes per network"}, w.nodes, 1, WnnParams::kMaxNodes);
  v.number({"centre_min", "", "random translations m_jp are drawn in [centre_min, centre_max] (scaled inputs)"},
           w.centre_min, io::yaml::finite());
  v.number({"centre_max", "", "upper end of the translations"}, w.centre_max, io::yaml::finite());
  v.number({"dilation_min", "", "random dilations d_jp are drawn in [dilation_min, dilation_max]"}, w.dilation_min,
           io::yaml::above(0.0));
  v.number({"dilation_max", "", "upper end of the dilations"}, w.dilation_max, io::yaml::above(0.0));
  if (v.reading()) {
    check_order(v, "centre_min", w.centre_min, "centre_max", w.centre_max);
    check_order(v, "dilation_min", w.dilation_min, "dilation_max", w.dilation_max);
  }
  v.u64({"seed", "", "seed of the random translations and dilations"}, w.seed);
  const int last = static_cast<int>(w.inputs.size()) - 1;
  v.integer_list({"grid_inputs", "", "indices of inputs whose translations are evenly spaced instead of random"},
                 w.grid_inputs, max_inputs, 0, std::max(last, 0));
  if (v.reading())
    for (std::size_t i = 0; i < w.grid_inputs.size(); ++i)
      for (std::size_t k = 0; k < i; ++k)
        if (w.grid_inputs[k] == w.grid_inputs[i])
          v.problem(fmt::format("grid_inputs[{}]", i),
                    fmt::format("must not repeat an index, got {}", w.grid_inputs[i]));
}

namespace {
void describe_smc_part(schema::Visitor& v, SmcParams& s, bool hybrid) {
  const schema::Range gain = io::yaml::at_least(0.0);
  describe_sliding_surface(v, s.lambda1, s.lambda2);
  v.numbers({"k", "rad/s^2", "switching gain, per joint"}, s.k.data(), 4, true, gain);
  v.number({"phi", "rad/s", "boundary-layer thickness Phi of sat(s / Phi)"}, s.phi, io::yaml::above(0.0));
  if (!hybrid) return;
  v.flag({"observer", "", "the WNN uncertainty observer (Upsilon_hat)"}, s.observer);
  v.flag({"compensator", "", "the adaptive error compensator (E_hat)"}, s.compensator);
  v.numbers({"lambda_c", "", "WNN learning rate, law (15)"}, s.lambda_c.data(), 4, true, gain);
  v.numbers({"lambda_e", "", "compensator learning rate, law (16)"}, s.lambda_e.data(), 4, true, gain);
  v.numbers({"sigma", "", "sigma-modification (leakage) of law (15); 0 = as printed"}, s.sigma.data(), 4, true, gain);
  v.numbers({"dead_zone", "rad/s", "no adaptation while |s| is inside it; 0 = off"}, s.dead_zone.data(), 4, true, gain);
  v.section({"wnn", "", "the wavelet networks of the observer"}, [&](schema::Visitor& w) { describe(w, s.wnn); });
}
}  // namespace

void describe(schema::Visitor& v, SmcParams& s) { describe_smc_part(v, s, true); }
void describe_classical_smc(schema::Visitor& v, SmcParams& s) { describe_smc_part(v, s, false); }

namespace {
std::unique_ptr<Controller> build_smc(const SmcParams& p, const std::string& name) {
  return std::make_unique<SlidingModeController>(p, name);
}
std::vector<std::string> smc_problems(const SmcParams& p, const std::string& prefix) { return p.problems(prefix); }
}  // namespace

// The classical SMC: SmcParams with neither observer nor compensator (always off).
ControllerType smc_controller_type() {
  ControllerType t;
  t.kind = "smc";
  t.display_name = "SMC";
  t.params_key = "smc";
  t.doc =
      "classical sliding-mode control: the hybrid SMC's surface, gain and boundary layer, no observer or compensator";
  t.style = {{"#009E73", "#7FCFB0", "#005A40", "#9ACD32"}, "dt (2,3)", 2.5};  // green, dotted
  const std::string why =
      "not used by kind smc (the classical SMC has no WNN observer or compensator; use kind hybrid_smc)";
  for (const char* key : {"observer", "compensator", "lambda_c", "lambda_e", "sigma", "dead_zone", "wnn"})
    t.unused_keys[key] = why;
  return make_controller_type<SmcParams>(
      t, SmcParams::classical(), describe_classical_smc,
      [](const SmcParams& p, const std::string& name) {
        SmcParams c = p;
        c.observer = false;
        c.compensator = false;
        return build_smc(c, name);
      },
      smc_problems);
}

ControllerType hybrid_smc_controller_type() {
  ControllerType t;
  t.kind = "hybrid_smc";
  t.display_name = "hybrid SMC";
  t.params_key = "smc";
  t.doc = "the paper's hybrid SMC: sliding mode with a WNN uncertainty observer and an adaptive error compensator";
  t.style = {{"#0072B2", "#56B4E9", "#003D5C", "#7F7FFF"}, "dt 1", 2.5};  // blue, solid
  return make_controller_type<SmcParams>(
      t, SmcParams::paper_hybrid(), describe, build_smc, smc_problems,
      [](const SmcParams& p) { return p.observer ? std::optional<std::uint64_t>(p.wnn.seed) : std::nullopt; });
}

CtcParams boundary_layer_equivalent_ctc(const SmcParams& p) {
  CtcParams c;
  const Vec4 k_phi = p.k / p.phi;
  c.kd = p.lambda1 + k_phi;
  c.kp = p.lambda2 + p.lambda1.cwiseProduct(k_phi);
  c.ki = p.lambda2.cwiseProduct(k_phi);
  return c;
}

SmcParams SmcParams::classical() {
  SmcParams p;
  p.observer = false;
  p.compensator = false;
  return p;
}

std::vector<std::string> SmcParams::problems(const std::string& prefix) const {
  std::vector<std::string> out;
  auto vec_check = [&](const char* name, const Vec4& v, bool strictly) {
    for (int l = 0; l < 4; ++l)
      if (!std::isfinite(v[l]) || (strictly ? !(v[l] > 0.0) : v[l] < 0.0))
        out.push_back(fmt::format("{}{}[{}]: must be {} 0, got {}", prefix, name, l, strictly ? ">" : ">=", v[l]));
  };
  vec_check("lambda1", lambda1, false);
  vec_check("lambda2", lambda2, false);
  vec_check("k", k, false);
  vec_check("lambda_c", lambda_c, false);
  vec_check("lambda_e", lambda_e, false);
  vec_check("sigma", sigma, false);
  vec_check("dead_zone", dead_zone, false);
  if (!std::isfinite(phi) || !(phi > 0.0)) out.push_back(fmt::format("{}phi: must be > 0, got {}", prefix, phi));
  if (observer) {
    auto w = wnn.problems(prefix + "wnn.");
    out.insert(out.end(), w.begin(), w.end());
  }
  return out;
}

SlidingModeController::SlidingModeController(const SmcParams& p, std::string name) : p_(p), name_(std::move(name)) {
  const auto pr = p_.problems(name_ + ".");
  if (!pr.empty()) {
    std::string msg = "invalid " + name_ + " parameters:";
    for (const auto& s : pr) msg += "\n  " + s;
    throw std::invalid_argument(msg);
  }
  if (p_.observer) {
    nodes_ = p_.wnn.nodes;
    bank_ = WaveletBank(p_.wnn, 4);
  }
  state_size_ = 4 + 4 * nodes_ + 4;
}

void SlidingModeController::initial_state(std::span<double> x) const {
  for (double& v : x) v = 0.0;  // int e = 0, w = 0, E_hat = 0 (paper)
}

void SlidingModeController::reset_at_impact(std::span<double> x) const {
  for (int l = 0; l < 4; ++l) x[l] = 0.0;
}

void SlidingModeController::compute(const ControlContext& ctx, std::span<const double> x, ControlOutput& out,
                                    std::span<double> dx) const {
  // Everything is read into locals before dx is written, through restrict
  // pointers: otherwise every store into dx may alias q, the reference or x,
  // and GCC versions each loop with runtime overlap checks.
  const Vec5& q = *ctx.q;
  const Vec5& dq = *ctx.dq;
  const GaitSample& r = *ctx.ref;
  const double* __restrict xs = x.data();
  double* __restrict dxs = dx.data();
  const int eh = e_hat_offset();
  double e[4], de[4], s[4], ddqd[4];
  laws::tracking_errors(q.data(), dq.data(), r, e, de);
  laws::sliding_surface(p_.lambda1, p_.lambda2, e, de, xs, s);
  for (int l = 0; l < 4; ++l) ddqd[l] = r.ddq[l + 1];
  double ups_hat[4] = {0.0, 0.0, 0.0, 0.0};
  double wnorm2 = 0.0;
  if (p_.observer) {
    // Node outputs of the four networks in one pass (WaveletBank); the
    // signals go in by kind, four joints at a time.
    WaveletBank::Signals sig;
    sig.set(WnnInput::Error, e);
    sig.set(WnnInput::ErrorRate, de);
    sig.set(WnnInput::Position, q.data() + 1);
    sig.set(WnnInput::Velocity, dq.data() + 1);
    sig.set(WnnInput::RefPosition, r.q.data() + 1);
    sig.set(WnnInput::RefVelocity, r.dq.data() + 1);
    sig.set(WnnInput::RefAcceleration, ddqd);
    sig.set_all(WnnInput::Phase, r.phase);
    sig.set_all(WnnInput::AnklePosition, q[0]);
    sig.set_all(WnnInput::AnkleVelocity, dq[0]);
    double xin[WaveletBank::kMaxNetworks * WnnParams::kMaxInputs];
    double gamma[WaveletBank::kMaxNetworks * WnnParams::kMaxNodes];
    bank_.inputs_from(sig, xin);
    bank_.outputs(xin, gamma);
    const int n_nodes = nodes_;
    for (int l = 0; l < 4; ++l) {
      const double* g = gamma + l * bank_.node_stride();
      const double* __restrict w = xs + weights_offset(l);
      double* __restrict dw = dxs + weights_offset(l);
      const double gain = std::abs(s[l]) > p_.dead_zone[l] ? p_.lambda_c[l] * s[l] : 0.0;
      const double leak = p_.lambda_c[l] * p_.sigma[l];  // sigma-modification (option; 0 by default)
      double y = 0.0;
      if (leak > 0.0) {
        for (int n = 0; n < n_nodes; ++n) {
          y += w[n] * g[n];
          dw[n] = gain * g[n] - leak * w[n];
          wnorm2 += w[n] * w[n];
        }
      } else {
        for (int n = 0; n < n_nodes; ++n) {
          y += w[n] * g[n];
          dw[n] = gain * g[n];
          wnorm2 += w[n] * w[n];
        }
      }
      ups_hat[l] = y;
    }
  }
  double e_hat[4];
  Vec4 Ua;
  laws::smc(p_.lambda1, p_.lambda2, p_.k, p_.phi, p_.compensator, p_.lambda_e, eh, r, e, de, s, ups_hat, xs, Ua.data(),
            dxs, e_hat);
  out.s = Eigen::Map<const Vec4>(s);
  out.upsilon_hat = Eigen::Map<const Vec4>(ups_hat);
  out.e_hat = Eigen::Map<const Vec4>(e_hat);
  out.wnn_weight_norm = std::sqrt(wnorm2);
  close_loop(*ctx.nominal, *ctx.ref, Ua, out.U, out.tau_q);
}

}  // namespace biped

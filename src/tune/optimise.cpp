#include "biped/tune/optimise.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/algorithms/pso.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/rng.hpp>
#include <pagmo/utils/generic.hpp>
#include <pagmo/utils/multi_objective.hpp>
#include <stdexcept>

namespace biped::tune {

namespace {

// Thrown from inside pagmo's evolve when the stop token is set or the budget is spent.
struct Stopped {};

// The search's coordinates: log10 of a log-scaled parameter, the value itself
// otherwise; an integer parameter is the nearest integer to the search's value.
double to_search(const Parameter& p, double v) { return p.scale == Scale::Log ? std::log10(v) : v; }
double from_search(const Parameter& p, double u) {
  double v = p.scale == Scale::Log ? std::pow(10.0, u) : u;
  if (p.integer) v = std::round(v);
  return std::clamp(v, p.min, p.max);  // pow(10, log10(max)) may round past max
}

// What every copy of the pagmo problem shares (pagmo copies the problem into
// each population and algorithm): the evaluations so far, the budget and the replay.
struct Search {
  const Evaluator* ev = nullptr;
  const TuneOptions* opt = nullptr;
  std::uint64_t budget = 0;
  TuneResult* result = nullptr;

  pagmo::vector_double fitness(const pagmo::vector_double& u) {
    const std::uint64_t i = result->history.size();
    if (i >= budget || (opt->stop && opt->stop->load())) throw Stopped{};
    const auto& params = ev->problem().spec.parameters;
    std::vector<double> x(params.size());
    for (std::size_t k = 0; k < x.size(); ++k) x[k] = i == 0 ? params[k].initial : from_search(params[k], u[k]);
    Evaluation e;
    const bool replayed = i < opt->replay.size();
    if (replayed) {
      e = opt->replay[i];
      if (std::memcmp(e.x.data(), x.data(), x.size() * sizeof(double)) != 0)
        throw std::invalid_argument(fmt::format(
            "history.csv row {}: the recorded parameters differ from the candidate the search proposes now: the file, "
            "the seed or the population changed since it was written",
            i + 1));
    } else {
      try {
        e = ev->evaluate(x);
      } catch (const std::invalid_argument& err) {  // a value the controller refuses: infeasible, the search goes on
        e.x = x;
        e.why = err.what();
        e.violating = ev->problem().spec.robots;
        e.objectives.assign(ev->problem().spec.objectives.size(), 2 * kPenalty);
      }
    }
    result->history.push_back(e);
    if (opt->on_evaluation) opt->on_evaluation(i, e, replayed);
    return e.objectives;
  }
};

struct Udp {
  std::shared_ptr<Search> s;
  pagmo::vector_double::size_type nobj = 1;
  pagmo::vector_double lo, hi;
  pagmo::vector_double fitness(const pagmo::vector_double& u) const { return s->fitness(u); }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const { return {lo, hi}; }
  pagmo::vector_double::size_type get_nobj() const { return nobj; }
  std::string get_name() const { return "biped tune"; }
};

pagmo::algorithm make_algorithm(Algorithm a, unsigned seed) {
  // One generation per evolve() call, the algorithm's state kept between calls
  // (`memory`), so the budget can end the search after any generation.
  switch (a) {
    case Algorithm::Pso:  // Clerc's constriction coefficients, the canonical variant 5
      return pagmo::algorithm{pagmo::pso(1u, 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u, true, seed)};
    case Algorithm::Cmaes:
      return pagmo::algorithm{pagmo::cmaes(1u, -1, -1, -1, -1, 0.5, 1e-12, 1e-12, true, true, seed)};
    case Algorithm::Sade: return pagmo::algorithm{pagmo::sade(1u, 2u, 1u, 1e-12, 1e-12, true, seed)};
    case Algorithm::Nsga2: return pagmo::algorithm{pagmo::nsga2(1u, 0.95, 10., 0.01, 50., seed)};
  }
  throw std::logic_error("tune: unknown algorithm");
}

std::vector<std::size_t> pareto_front(const TuneResult& r) {
  std::vector<std::size_t> feasible;
  std::vector<pagmo::vector_double> points;
  for (std::size_t i = 0; i < r.history.size(); ++i)
    if (r.history[i].feasible) {
      feasible.push_back(i);
      points.push_back(r.history[i].objectives);
    }
  if (points.size() < 2) return feasible;
  const auto fronts = std::get<0>(pagmo::fast_non_dominated_sorting(points));
  std::vector<std::size_t> front;
  for (const auto j : fronts.front()) front.push_back(feasible[j]);
  std::sort(front.begin(), front.end(),
            [&](std::size_t a, std::size_t b) { return r.history[a].objectives < r.history[b].objectives; });
  // Repeated points (the same objectives from the same x) once.
  front.erase(
      std::unique(front.begin(), front.end(),
                  [&](std::size_t a, std::size_t b) { return r.history[a].objectives == r.history[b].objectives; }),
      front.end());
  return front;
}

}  // namespace

std::uint64_t planned_evaluations(std::uint64_t budget, std::uint64_t population) {
  if (population == 0 || budget < population) return 0;
  return population + (budget - population) / population * population;
}

bool TuneResult::any_feasible() const {
  return std::any_of(history.begin(), history.end(), [](const Evaluation& e) { return e.feasible; });
}

TuneResult run_tune(const Evaluator& ev, const TuneOptions& opt) {
  const TuneSpec& spec = ev.problem().spec;
  TuneResult r;
  r.budget = opt.budget ? opt.budget : spec.budget;
  r.seed = opt.seed_given ? opt.seed : spec.seed;
  r.population = population_of(spec);
  if (const std::string why = budget_problem(spec, r.budget, "--budget"); !why.empty())
    throw std::invalid_argument(why);

  auto search = std::make_shared<Search>();
  search->ev = &ev;
  search->opt = &opt;
  search->budget = r.budget;
  search->result = &r;
  Udp udp{search, spec.objectives.size(), {}, {}};
  for (const Parameter& p : spec.parameters) {
    udp.lo.push_back(to_search(p, p.min));
    udp.hi.push_back(to_search(p, p.max));
  }
  // pagmo's seeds are 32-bit; the 64-bit seed folds into one.
  const auto seed32 = static_cast<unsigned>((r.seed ^ (r.seed >> 32)) & 0xffffffffu);
  try {
    pagmo::problem prob{udp};
    // The first member is the file's gains (fitness() substitutes them for
    // evaluation 0), the others uniform in the box.
    pagmo::population pop{prob, 0u, seed32};
    pagmo::detail::random_engine_type rng(seed32);
    pagmo::vector_double x0;
    for (const Parameter& p : spec.parameters) x0.push_back(to_search(p, p.initial));
    pop.push_back(x0);
    while (pop.size() < r.population) pop.push_back(pagmo::random_decision_vector(prob, rng));
    pagmo::algorithm algo = make_algorithm(spec.algorithm, seed32);
    while (r.history.size() + r.population <= r.budget) {
      const std::size_t before = r.history.size();
      pop = algo.evolve(pop);
      if (r.history.size() == before) {  // the algorithm met its own tolerance: converged
        r.converged = true;
        break;
      }
      ++r.generations;
    }
  } catch (const Stopped&) {
  }
  r.interrupted = opt.stop && opt.stop->load();
  r.best = 0;
  for (std::size_t i = 0; i < r.history.size(); ++i)
    if (r.history[i].feasible && (!r.history[r.best].feasible || r.history[i].cost() < r.history[r.best].cost()))
      r.best = i;
  if (spec.objectives.size() > 1) r.pareto = pareto_front(r);
  return r;
}

}  // namespace biped::tune

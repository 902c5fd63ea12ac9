#pragma once
// The search: a pagmo2 algorithm (PSO, CMA-ES, self-adaptive DE, or NSGA-II
// for several objectives) over the parameters' box, log-scaled parameters
// searched in log10. The population's first member is the file's own gains,
// the rest drawn uniformly in the box from the seed; the algorithm then evolves
// one generation at a time (its memory kept between generations) until the
// budget is spent. Candidates are evaluated one after the other (each spread
// over the threads by robot), so a seed gives the same sequence of candidates
// on any thread count: a run is reproducible and a stopped one resumable by
// replaying its history (the recorded evaluations are not recomputed).
#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

#include "biped/tune/evaluator.hpp"

namespace biped::tune {

struct TuneOptions {
  std::uint64_t budget = 0;  // 0: the spec's
  std::uint64_t seed = 0;
  bool seed_given = false;  // else the spec's
  // Evaluations already made by a stopped run of the same file and seed, in
  // order: each is checked against the candidate the search proposes (same x,
  // bit for bit) and reused instead of recomputed.
  std::vector<Evaluation> replay;
  // Once it reads true no further candidate is evaluated (a signal handler may set it).
  const std::atomic<bool>* stop = nullptr;
  // After each evaluation (replayed ones included): index, the evaluation,
  // whether it was replayed.
  std::function<void(std::uint64_t, const Evaluation&, bool)> on_evaluation;
};

struct TuneResult {
  std::vector<Evaluation> history;  // every evaluation, in order; [0] is the file's gains
  std::size_t best = 0;             // index of the lowest feasible cost (first objective); 0 if none is feasible
  std::vector<std::size_t> pareto;  // several objectives: the feasible non-dominated evaluations, by first objective
  std::uint64_t budget = 0, seed = 0, population = 0, generations = 0;
  bool interrupted = false;  // the stop token ended it before the budget
  bool converged = false;    // the algorithm stopped on its own tolerance before the budget
  bool any_feasible() const;
};

// The evaluations a budget buys: the first population and as many whole
// generations as fit (a generation is `population` evaluations).
std::uint64_t planned_evaluations(std::uint64_t budget, std::uint64_t population);

// Throws std::invalid_argument when a replayed evaluation differs from the
// candidate proposed (the file, seed or population changed).
TuneResult run_tune(const Evaluator& ev, const TuneOptions& opt);

}  // namespace biped::tune

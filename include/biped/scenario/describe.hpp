#pragma once
// The schema of every scenario section: one describe() per struct
// (schema/visitor.hpp). The controllers' parameter structs describe themselves
// beside their laws (control/ctc.hpp, control/hybrid_smc.hpp, registry.hpp).
#include "biped/schema/visitor.hpp"
#include "biped/sim/scenario.hpp"
#include "biped/walk/walk.hpp"

namespace biped::schema {

void describe(Visitor& v, LinkParams& l);
void describe(Visitor& v, ModelParams& m);
void describe(Visitor& v, RotorParams& r);
void describe(Visitor& v, Sinusoid& s);
void describe(Visitor& v, UncertaintyLaw& u);
void describe(Visitor& v, GaitParams& g);        // the clock gait
void describe(Visitor& v, PhaseGaitParams& g);   // the phase gait
void describe(Visitor& v, BezierGaitParams& g);  // the Bezier gait (virtual constraints)
void describe(Visitor& v, SimOptions& s);
void describe(Visitor& v, SensingOptions& s, std::uint64_t& seed);  // with the noise streams' seed
void describe(Visitor& v, ActuationOptions& a);
void describe(Visitor& v, WalkOptions& w);
// The pushes (walking: with step and phase) and the walking environment (sim/environment.hpp).
void describe(Visitor& v, std::vector<Push>& pushes, bool walking);
void describe(Visitor& v, EnvironmentOptions& e);
// The whole single-step scenario, top level.
void describe(Visitor& v, Scenario& sc);

// Bounds that keep a scenario runnable in memory and time (and its loader
// bounded: the gait check samples every millisecond of the period).
inline constexpr double kMaxPeriodS = 60.0;
inline constexpr int kMaxSubsteps = 1000;
inline constexpr int kMaxAdaptiveSteps = 10000000;  // sim.max_steps: the RK4 runs' bound on steps per run
inline constexpr int kMaxTrials = 100000;
inline constexpr int kMaxWalkStepCount = 100000;
inline constexpr double kMinWalkDt = 1e-6, kMaxWalkDt = 0.1;

}  // namespace biped::schema

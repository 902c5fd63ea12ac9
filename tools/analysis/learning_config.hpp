#pragma once
// The learning configuration of docs/RESULTS.md: a hybrid SMC whose WNN
// demonstrably learns the paper's uncertainty. Shared by tools/analysis and
// tests/test_learning.cpp so the documented numbers and the asserted ones come
// from the same parameters.
//
// Departures from the paper's hybrid SMC (everything else, including the
// sliding surface, k, Phi, lambda_E and law (15) itself, is the paper's):
//  - one WNN input, the gait phase 2 phase - 1 in [-1, 1] (scale 1), instead
//    of five signals: on the repeated step Upsilon is a function of time;
//  - 32 nodes instead of 4, translations on an evenly spaced grid over
//    [-1.2, 1.2] (WnnParams::grid_inputs), dilation 0.12 (about 1.4 node
//    spacings) for every node;
//  - lambda_C = 1e6 instead of 0.1: the effective LMS rate is lambda_C Phi / k,
//    so the paper's 0.1 adapts at 5e-5 1/s;
//  - repeated steps (Scenario::trials, weights carried over), kLearningTrials.
#include "biped/control/hybrid_smc.hpp"

namespace biped::analysis {

inline constexpr int kLearningTrials = 30;

inline SmcParams learning_hybrid() {
  SmcParams p = SmcParams::paper_hybrid();
  p.wnn.inputs = {WnnInput::Phase};
  p.wnn.input_scale = {1.0};
  p.wnn.nodes = 32;
  p.wnn.grid_inputs = {0};
  p.wnn.centre_min = -1.2;
  p.wnn.centre_max = 1.2;
  p.wnn.dilation_min = 0.12;
  p.wnn.dilation_max = 0.12;
  p.lambda_c = Vec4::Constant(1e6);
  return p;
}

}  // namespace biped::analysis

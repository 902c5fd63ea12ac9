#include <gtest/gtest.h>

#include "biped/model/model.hpp"

TEST(Smoke, PaperModelBuilds) {
  const biped::Model m(biped::ModelParams::paper());
  EXPECT_NEAR(m.total_mass(), 14.79 + 2 * 5.28 + 2 * 2.23, 1e-12);
}

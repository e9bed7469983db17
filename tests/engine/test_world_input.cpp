// The World rejects impossible bodies at once, with std::invalid_argument.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "physics_util.h"

using namespace scarp;
using scarp::testing::material;
using scarp::testing::wall;

TEST(WorldInput, ZeroLengthWallThrows) {
  World w;
  EXPECT_THROW(w.add_wall(wall(0.1, 0.2, 0.1, 0.2)), std::invalid_argument);
  EXPECT_THROW(w.add_wall(wall(0.0, 0.0, 0.0, 0.0)), std::invalid_argument);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(w.add_wall(wall(nan, 0.0, 1.0, 0.0)), std::invalid_argument);
  EXPECT_TRUE(w.walls().empty());
  EXPECT_NO_THROW(w.add_wall(wall(0.0, 0.0, 1e-6, 0.0)));
  EXPECT_EQ(w.walls().size(), 1u);
}

TEST(WorldInput, NonPositiveOrNanRadiusThrows) {
  World::Settings s;
  s.threads = 1;
  World w(s);
  const BallMaterial m = material(1e7, 0.5, 0.7);
  EXPECT_THROW(w.add_ball(0.0, 0.0, 0.0, m), std::invalid_argument);
  EXPECT_THROW(w.add_ball(0.0, 0.0, -1e-3, m), std::invalid_argument);
  EXPECT_THROW(w.add_ball(0.0, 0.0, std::numeric_limits<double>::quiet_NaN(), m),
               std::invalid_argument);
  EXPECT_THROW(w.add_ball(0.0, 0.0, std::numeric_limits<double>::infinity(), m),
               std::invalid_argument);
  EXPECT_THROW(w.add_ball(std::numeric_limits<double>::quiet_NaN(), 0.0, 1e-3, m),
               std::invalid_argument);
  EXPECT_EQ(w.size(), 0u);  // nothing half-added
  EXPECT_NO_THROW(w.add_ball(0.0, 0.0, 1e-3, m));
  EXPECT_EQ(w.size(), 1u);
  w.step(1);  // a world with one ball still steps
  EXPECT_EQ(w.size(), 1u);
}

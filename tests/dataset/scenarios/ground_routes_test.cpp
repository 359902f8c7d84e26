#include "dataset/scenarios/ground_routes.h"

#include <catch2/catch.hpp>

#include "dataset/core/random.h"

namespace rrbench {
namespace {

FloorMap RandomFactory(Rng& rng, int obstacle_count) {
  FloorMap map;
  map.radius = 6.0;
  while (static_cast<int>(map.obstacles.size()) < obstacle_count) {
    FloorObstacle obstacle;
    const double r = rng.Uniform(0.5, 4.5), angle = rng.Uniform(0, 2 * M_PI);
    obstacle.centre = Eigen::Vector2d(r * std::cos(angle), r * std::sin(angle));
    obstacle.half_extent = Eigen::Vector2d(rng.Uniform(0.2, 0.8), rng.Uniform(0.2, 0.8));
    obstacle.yaw = rng.Uniform(0, M_PI);
    obstacle.height = rng.Uniform(0.5, 2.0);
    map.obstacles.push_back(obstacle);
  }
  return map;
}

TEST_CASE("Planned robots never meet an obstacle, the boundary or each other", "[ground_routes]") {
  Rng rng(61);
  const RoutePlannerOptions options;
  for (int trial = 0; trial < 4; ++trial) {
    const FloorMap map = RandomFactory(rng, 5 + trial % 3);
    const RoutePlanner planner(map, options);
    const double dt = 1.0 / 30.0;
    const int steps = 450;  // 15 s
    const auto robots = planner.Plan(3, steps, dt, 100 + trial);
    REQUIRE(robots.size() == 3);
    double travelled = 0.0;
    for (size_t a = 0; a < robots.size(); ++a) {
      REQUIRE(static_cast<int>(robots[a].positions.size()) == steps);
      for (int step = 0; step < steps; ++step) {
        const Eigen::Vector2d& position = robots[a].positions[step];
        REQUIRE(planner.IsFree(position, options.robot_radius));
        if (step > 0) {
          const double moved = (position - robots[a].positions[step - 1]).norm();
          REQUIRE(moved <= options.max_speed * dt + 1e-9);
          travelled += moved;
        }
        for (size_t b = a + 1; b < robots.size(); ++b) {
          REQUIRE((position - robots[b].positions[step]).norm() >= 2.0 * options.robot_radius);
        }
      }
    }
    CHECK(travelled > 3 * 5.0);  // the robots do drive around
  }
}

TEST_CASE("Route planning is deterministic for a seed", "[ground_routes]") {
  Rng rng(62);
  const RoutePlanner planner(RandomFactory(rng, 6), RoutePlannerOptions());
  const auto a = planner.Plan(3, 200, 1.0 / 30, 5);
  const auto b = planner.Plan(3, 200, 1.0 / 30, 5);
  const auto c = planner.Plan(3, 200, 1.0 / 30, 6);
  CHECK(a[2].positions == b[2].positions);
  CHECK(a[2].positions != c[2].positions);
}

TEST_CASE("Obstacle distance is zero inside and Euclidean outside", "[ground_routes]") {
  FloorObstacle obstacle;
  obstacle.centre = Eigen::Vector2d(1, 0);
  obstacle.half_extent = Eigen::Vector2d(0.5, 0.25);
  obstacle.yaw = M_PI / 2;  // the long side now runs along y
  CHECK(obstacle.Distance(Eigen::Vector2d(1, 0.4)) == 0.0);
  CHECK(obstacle.Distance(Eigen::Vector2d(1.5, 0)) == Approx(0.25));
  CHECK(obstacle.Distance(Eigen::Vector2d(1, 1)) == Approx(0.5));
}

}  // namespace
}  // namespace rrbench

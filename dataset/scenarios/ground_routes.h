#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace rrbench {

/// A box obstacle standing on the floor: centre (x, y), half extents along its own axes, yaw
/// about +z (radians) and height (metres).
struct FloorObstacle {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  Eigen::Vector2d half_extent = Eigen::Vector2d::Constant(0.5);
  double yaw = 0.0;
  double height = 1.0;

  /// Distance from `point` to the obstacle's footprint (0 inside).
  double Distance(const Eigen::Vector2d& point) const;
};

/// Where ground robots may drive: a disc of `radius` around the origin minus the obstacles.
struct FloorMap {
  double radius = 6.0;
  std::vector<FloorObstacle> obstacles;
};

/// A robot's planar motion: position and heading at each time step.
struct GroundTrajectory {
  std::vector<Eigen::Vector2d> positions;
  std::vector<double> headings;  ///< yaw about +z, radians
};

/// Options of RoutePlanner, with Dingo-like defaults.
struct RoutePlannerOptions {
  double robot_radius = 0.43;   ///< bounding circle of the footprint (a 0.681 x 0.531 m Dingo)
  double clearance = 0.15;      ///< extra distance kept from obstacles, the boundary and other robots
  double max_speed = 1.0;       ///< m/s
  double max_turn_rate = 2.0;   ///< rad/s
  double cell_size = 0.05;      ///< metres, of the planning grid
  int waypoints = 6;            ///< random goals per robot, visited in order
  int attempts = 50;            ///< random route draws per robot before giving up
};

/// Plans collision-free routes for several ground robots in a FloorMap.
///
/// Each robot visits random free goals in order along shortest grid paths (A* on an occupancy
/// grid of the map with obstacles grown by robot_radius + clearance), shortcut-smoothed and driven
/// at max_speed with turns limited by max_turn_rate. Robots are planned one after another; a
/// later robot waits whenever moving on would bring it closer than 2 robot_radius + clearance to
/// an earlier one, and its whole route is drawn again when waiting cannot avoid that. Every draw
/// comes from the seed.
class RoutePlanner {
 public:
  RoutePlanner(const FloorMap& map, const RoutePlannerOptions& options);

  /// Trajectories of `robot_count` robots over `steps` time steps of `dt` seconds; throws
  /// std::runtime_error when no collision-free set is found (too crowded a map).
  std::vector<GroundTrajectory> Plan(int robot_count, int steps, double dt, uint64_t seed) const;

  /// True when a disc of `radius` at `point` lies inside the map and clear of every obstacle.
  bool IsFree(const Eigen::Vector2d& point, double radius) const;

 private:
  std::vector<Eigen::Vector2d> GridPath(const Eigen::Vector2d& from, const Eigen::Vector2d& to) const;
  bool SegmentFree(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  FloorMap map_;
  RoutePlannerOptions options_;
  int grid_size_ = 0;
  std::vector<uint8_t> free_;  ///< grid_size_^2 cells, row-major from (-radius, -radius)
};

}  // namespace rrbench

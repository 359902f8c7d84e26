#include "dataset/scenarios/ground_routes.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <stdexcept>

#include "dataset/core/random.h"

namespace rrbench {

double FloorObstacle::Distance(const Eigen::Vector2d& point) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Eigen::Vector2d offset = point - centre;
  const Eigen::Vector2d local(c * offset.x() + s * offset.y(), -s * offset.x() + c * offset.y());
  const Eigen::Vector2d outside = (local.cwiseAbs() - half_extent).cwiseMax(0.0);
  return outside.norm();
}

RoutePlanner::RoutePlanner(const FloorMap& map, const RoutePlannerOptions& options) : map_(map), options_(options) {
  grid_size_ = static_cast<int>(std::ceil(2.0 * map_.radius / options_.cell_size));
  free_.assign(static_cast<size_t>(grid_size_) * grid_size_, 0);
  const double inflation = options_.robot_radius + options_.clearance;
  for (int row = 0; row < grid_size_; ++row) {
    for (int col = 0; col < grid_size_; ++col) {
      const Eigen::Vector2d centre(-map_.radius + (col + 0.5) * options_.cell_size,
                                   -map_.radius + (row + 0.5) * options_.cell_size);
      free_[row * grid_size_ + col] = IsFree(centre, inflation) ? 1 : 0;
    }
  }
}

bool RoutePlanner::IsFree(const Eigen::Vector2d& point, double radius) const {
  if (point.norm() + radius > map_.radius) return false;
  for (const FloorObstacle& obstacle : map_.obstacles) {
    if (obstacle.Distance(point) < radius) return false;
  }
  return true;
}

bool RoutePlanner::SegmentFree(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  const double inflation = options_.robot_radius + options_.clearance;
  const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.5 * options_.cell_size))));
  for (int k = 0; k <= steps; ++k) {
    if (!IsFree(a + (b - a) * (static_cast<double>(k) / steps), inflation)) return false;
  }
  return true;
}

std::vector<Eigen::Vector2d> RoutePlanner::GridPath(const Eigen::Vector2d& from, const Eigen::Vector2d& to) const {
  auto cell_of = [&](const Eigen::Vector2d& p) {
    const int col = std::clamp(static_cast<int>((p.x() + map_.radius) / options_.cell_size), 0, grid_size_ - 1);
    const int row = std::clamp(static_cast<int>((p.y() + map_.radius) / options_.cell_size), 0, grid_size_ - 1);
    return row * grid_size_ + col;
  };
  auto centre_of = [&](int cell) {
    return Eigen::Vector2d(-map_.radius + (cell % grid_size_ + 0.5) * options_.cell_size,
                           -map_.radius + (cell / grid_size_ + 0.5) * options_.cell_size);
  };
  const int start = cell_of(from), goal = cell_of(to);
  if (!free_[start] || !free_[goal]) return {};
  std::vector<double> cost(free_.size(), 1e18);
  std::vector<int> parent(free_.size(), -1);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  cost[start] = 0.0;
  open.push({0.0, start});
  const Eigen::Vector2d goal_centre = centre_of(goal);
  while (!open.empty()) {
    const auto [priority, cell] = open.top();
    open.pop();
    if (cell == goal) break;
    const double heuristic = (centre_of(cell) - goal_centre).norm();
    if (priority > cost[cell] + heuristic + 1e-9) continue;
    const int row = cell / grid_size_, col = cell % grid_size_;
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        if (dr == 0 && dc == 0) continue;
        const int r = row + dr, c = col + dc;
        if (r < 0 || c < 0 || r >= grid_size_ || c >= grid_size_) continue;
        const int next = r * grid_size_ + c;
        if (!free_[next]) continue;
        const double step = options_.cell_size * ((dr != 0 && dc != 0) ? M_SQRT2 : 1.0);
        if (cost[cell] + step < cost[next]) {
          cost[next] = cost[cell] + step;
          parent[next] = cell;
          open.push({cost[next] + (centre_of(next) - goal_centre).norm(), next});
        }
      }
    }
  }
  if (parent[goal] < 0 && goal != start) return {};
  std::vector<Eigen::Vector2d> path;
  for (int cell = goal; cell != -1; cell = parent[cell]) path.push_back(centre_of(cell));
  std::reverse(path.begin(), path.end());
  // Shortcut smoothing: keep a point only where the straight line from the last kept one is blocked.
  std::vector<Eigen::Vector2d> smooth = {path.front()};
  size_t anchor = 0;
  for (size_t k = 2; k < path.size(); ++k) {
    if (!SegmentFree(path[anchor], path[k])) {
      anchor = k - 1;
      smooth.push_back(path[anchor]);
    }
  }
  if (path.size() > 1) smooth.push_back(path.back());
  return smooth;
}

std::vector<GroundTrajectory> RoutePlanner::Plan(int robot_count, int steps, double dt, uint64_t seed) const {
  const double separation = 2.0 * options_.robot_radius + options_.clearance;
  const double inflation = options_.robot_radius + options_.clearance;
  std::vector<GroundTrajectory> planned;
  for (int robot = 0; robot < robot_count; ++robot) {
    bool found = false;
    for (int attempt = 0; attempt < options_.attempts && !found; ++attempt) {
      Rng rng(DeriveSeed(seed, static_cast<uint64_t>(robot) * 1000 + attempt));
      auto random_free_point = [&]() -> Eigen::Vector2d {
        for (int tries = 0; tries < 1000; ++tries) {
          const double r = map_.radius * std::sqrt(rng.Uniform()), angle = rng.Uniform(0.0, 2.0 * M_PI);
          const Eigen::Vector2d point(r * std::cos(angle), r * std::sin(angle));
          if (IsFree(point, inflation + options_.cell_size)) return point;
        }
        throw std::runtime_error("RoutePlanner: the map has no free space for a robot");
      };
      // A route: start, then goals joined by grid paths.
      Eigen::Vector2d start = random_free_point();
      bool start_clear = true;
      for (const GroundTrajectory& other : planned) {
        if ((other.positions.front() - start).norm() < separation + 0.2) start_clear = false;
      }
      if (!start_clear) continue;
      std::vector<Eigen::Vector2d> route = {start};
      for (int goal = 0; goal < options_.waypoints; ++goal) {
        const std::vector<Eigen::Vector2d> leg = GridPath(route.back(), random_free_point());
        if (leg.size() < 2) continue;
        route.insert(route.end(), leg.begin() + 1, leg.end());
      }
      if (route.size() < 2) continue;
      // Drive it: turn towards the next corner, move when facing it, wait when an earlier robot is near.
      GroundTrajectory trajectory;
      Eigen::Vector2d position = route[0];
      double heading = std::atan2(route[1].y() - route[0].y(), route[1].x() - route[0].x());
      size_t target = 1;
      bool collided = false;
      for (int step = 0; step < steps && !collided; ++step) {
        trajectory.positions.push_back(position);
        trajectory.headings.push_back(heading);
        for (const GroundTrajectory& other : planned) {
          if ((other.positions[step] - position).norm() < separation) collided = true;
        }
        if (target >= route.size()) continue;  // route done: stay
        const Eigen::Vector2d to_target = route[target] - position;
        const double wanted = std::atan2(to_target.y(), to_target.x());
        const double turn = std::remainder(wanted - heading, 2.0 * M_PI);
        const double max_turn = options_.max_turn_rate * dt;
        heading += std::clamp(turn, -max_turn, max_turn);
        if (std::abs(turn) > 0.3) continue;  // turn on the spot first
        const double advance = std::min(options_.max_speed * dt, to_target.norm());
        const Eigen::Vector2d next = position + advance * Eigen::Vector2d(std::cos(heading), std::sin(heading));
        bool blocked = !IsFree(next, options_.robot_radius);
        for (const GroundTrajectory& other : planned) {
          const int ahead = std::min(step + 1, static_cast<int>(other.positions.size()) - 1);
          if ((other.positions[ahead] - next).norm() < separation + 0.05) blocked = true;
        }
        if (!blocked) position = next;
        if ((route[target] - position).norm() < 1e-6 || to_target.norm() <= advance + 1e-9) {
          if (!blocked) ++target;
        }
      }
      if (!collided) {
        planned.push_back(trajectory);
        found = true;
      }
    }
    if (!found) throw std::runtime_error("RoutePlanner: no collision-free route found for robot " + std::to_string(robot));
  }
  return planned;
}

}  // namespace rrbench

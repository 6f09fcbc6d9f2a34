// The exceeded control's escape-path search: a goal-biased RRT over the two
// finger points in the object frame, subject to the finger distance <= D and
// each finger at least a clearance from the object. It uses only the object
// geometry (signed distances), never the caging roadmap.
#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "caging/support/cancellation.h"
#include "internal.h"

namespace caging::validation::detail {
namespace {

struct Node {
  Vec3 a, b;
  int parent;
};

double dist2(const Node& n, const Vec3& a, const Vec3& b) { return (n.a - a).squaredNorm() + (n.b - b).squaredNorm(); }

}  // namespace

bool segment_free(const Object& object, const Vec3& a0, const Vec3& b0, const Vec3& a1, const Vec3& b1,
                  double clearance) {
  // Both fingers move linearly; the signed distance is 1-Lipschitz, so we may
  // advance by the slack above the floor (0.93 of the start clearance, i.e.
  // about 1.02 r: the spheres pass the object without touching it).
  const double floor_c = 0.93 * clearance;
  const double la = (a1 - a0).norm(), lb = (b1 - b0).norm();
  const double len = std::max(la, lb);
  double s = 0.0;
  for (int guard = 0; guard < 100000; ++guard) {
    const Vec3 a = a0 + s * (a1 - a0), b = b0 + s * (b1 - b0);
    const double da = signed_distance(object, a), db = signed_distance(object, b);
    const double slack = std::min(da, db) - floor_c;
    if (slack < 0) return false;
    if (s >= 1.0) return true;
    const double step = std::max(slack, 0.05 * clearance);
    s = len > 0 ? std::min(1.0, s + step / len) : 1.0;
  }
  return false;
}

// Smallest finger distance along the linear interpolation (a0,b0) -> (a1,b1).
double min_distance_along(const Vec3& a0, const Vec3& b0, const Vec3& a1, const Vec3& b1) {
  const Vec3 u = b0 - a0, v = (b1 - a1) - u;
  const double vv = v.squaredNorm();
  const double s = vv > 0 ? std::clamp(-u.dot(v) / vv, 0.0, 1.0) : 0.0;
  return (u + s * v).norm();
}

std::vector<std::array<Vec3, 2>> search_escape_path(const Object& object, const ProtocolSetup& setup,
                                                    const Vec3& centroid, double min_distance,
                                                    double max_distance, Rng& rng, int max_iterations) {
  // The finger distance must stay in [min_distance, max_distance]; the upper
  // bound is convex along a linear move, the lower one is checked exactly.
  auto distance_ok = [&](const Vec3& a0, const Vec3& b0, const Vec3& a1, const Vec3& b1) {
    return (a1 - b1).norm() <= max_distance && min_distance_along(a0, b0, a1, b1) >= min_distance;
  };
  const int dim = setup.dimension;
  const double L = setup.circumradius;
  const double clearance = setup.clearance;
  // Goal: both fingers outside the ball of radius L + 1.5 r about the
  // centroid (clear of the object, but not yet certified escaped: physics
  // must still carry the object away).
  const double goal_radius = L + 1.5 * setup.finger_radius;
  const double step = 0.2 * L;
  const double box = L + max_distance + 0.3 * L;
  auto flat = [&](Vec3 v) {
    if (dim == 2) v.z() = 0.0;
    return v;
  };
  auto random_point = [&]() {
    return flat(centroid + Vec3(rng.uniform(-box, box), rng.uniform(-box, box), rng.uniform(-box, box)));
  };
  auto random_dir = [&]() {
    Vec3 v = flat(Vec3(rng.normal(), rng.normal(), rng.normal()));
    return v.norm() > 1e-12 ? Vec3(v.normalized()) : Vec3(Vec3::UnitX());
  };
  std::vector<Node> tree{{setup.start[0], setup.start[1], -1}};
  int goal_node = -1;
  for (int it = 0; it < max_iterations && goal_node < 0; ++it) {
    if (cancellation_requested()) break;  // the trial loop throws Cancelled
    // Sample a formation: a midpoint and a direction, distance <= D; 10 %
    // of the time a goal formation outside the escape ball.
    // 20 % goal formations, 30 % uniform in the box, 15 % local
    // perturbations of a random tree node, 20 % translations and 15 %
    // rotations of one (grow the tree along the narrow corridors where the
    // fingers straddle a wall).
    Vec3 sa, sb;
    const double kind = rng.uniform();
    auto random_node = [&]() -> const Node& {
      return tree[static_cast<std::size_t>(rng.uniform() * static_cast<double>(tree.size()))];
    };
    if (kind < 0.15) {
      const Node& n = random_node();
      const double sigma = 0.1 * L;
      sa = flat(n.a + sigma * Vec3(rng.normal(), rng.normal(), rng.normal()));
      sb = flat(n.b + sigma * Vec3(rng.normal(), rng.normal(), rng.normal()));
    } else if (kind < 0.35) {
      // A translation of the whole formation with a small change of its
      // shape: the moves that slide two fingers straddling a wall along it
      // (the culled box's 0.5-thick walls, a corridor that independent
      // perturbations of each finger almost never stay in).
      const Node& n = random_node();
      const Vec3 shift = 0.15 * L * Vec3(rng.normal(), rng.normal(), rng.normal());
      const double sigma = 0.01 * L;
      sa = flat(n.a + shift + sigma * Vec3(rng.normal(), rng.normal(), rng.normal()));
      sb = flat(n.b + shift + sigma * Vec3(rng.normal(), rng.normal(), rng.normal()));
    } else if (kind < 0.5) {
      // A rigid rotation of the formation about one finger or the midpoint:
      // the moves that swing a straddling pair around a wall's edge (the
      // culled box's hole rim).
      const Node& n = random_node();
      const double which = rng.uniform();
      const Vec3 pivot = which < 1.0 / 3 ? n.a : which < 2.0 / 3 ? n.b : Vec3(0.5 * (n.a + n.b));
      const Vec3 axis = dim == 2 ? Vec3(Vec3::UnitZ()) : random_dir();
      const Eigen::Matrix3d rot = Eigen::AngleAxisd(0.4 * rng.normal(), axis).toRotationMatrix();
      sa = flat(pivot + rot * (n.a - pivot));
      sb = flat(pivot + rot * (n.b - pivot));
    } else {
      const Vec3 dir = random_dir();
      const double d = rng.uniform(min_distance, max_distance);
      const Vec3 mid = kind < 0.7 ? flat(centroid + (goal_radius + 0.5 * d + 0.1 * L) * random_dir()) : random_point();
      sa = mid - 0.5 * d * dir;
      sb = mid + 0.5 * d * dir;
    }
    // Nearest node (in either finger labelling).
    int best = 0;
    bool swap = false;
    double bd = 1e300;
    for (std::size_t i = 0; i < tree.size(); ++i) {
      const double d1 = dist2(tree[i], sa, sb), d2 = dist2(tree[i], sb, sa);
      if (d1 < bd) bd = d1, best = static_cast<int>(i), swap = false;
      if (d2 < bd) bd = d2, best = static_cast<int>(i), swap = true;
    }
    const Vec3 ta = swap ? sb : sa, tb = swap ? sa : sb;
    const Node& n = tree[static_cast<std::size_t>(best)];
    const double span = std::max((ta - n.a).norm(), (tb - n.b).norm());
    const double f = span > step ? step / span : 1.0;
    const Vec3 na = n.a + f * (ta - n.a), nb = n.b + f * (tb - n.b);
    if (!distance_ok(n.a, n.b, na, nb)) continue;
    if (!segment_free(object, n.a, n.b, na, nb, clearance)) continue;
    tree.push_back({na, nb, best});
    if ((na - centroid).norm() > goal_radius && (nb - centroid).norm() > goal_radius)
      goal_node = static_cast<int>(tree.size()) - 1;
  }
  std::vector<std::array<Vec3, 2>> path;
  if (goal_node < 0) return path;
  for (int i = goal_node; i >= 0; i = tree[static_cast<std::size_t>(i)].parent)
    path.push_back({tree[static_cast<std::size_t>(i)].a, tree[static_cast<std::size_t>(i)].b});
  std::reverse(path.begin(), path.end());
  // Random shortcutting.
  for (int pass = 0; pass < 100 && path.size() > 2; ++pass) {
    const std::size_t i = static_cast<std::size_t>(rng.uniform() * static_cast<double>(path.size()));
    const std::size_t j = static_cast<std::size_t>(rng.uniform() * static_cast<double>(path.size()));
    const std::size_t lo = std::min(i, j), hi = std::max(i, j);
    if (hi - lo < 2) continue;
    if (distance_ok(path[lo][0], path[lo][1], path[hi][0], path[hi][1]) &&
        segment_free(object, path[lo][0], path[lo][1], path[hi][0], path[hi][1], clearance))
      path.erase(path.begin() + static_cast<std::ptrdiff_t>(lo + 1), path.begin() + static_cast<std::ptrdiff_t>(hi));
  }
  return path;
}

}  // namespace caging::validation::detail

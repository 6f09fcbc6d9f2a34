#include "caging/solvers/finger_constraints.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include <Eigen/Geometry>

#include "caging/support/error.h"

namespace caging {

std::string to_string(const FingerConstraint& c) {
  std::ostringstream s;
  s.precision(17);
  switch (c.kind) {
    case FingerConstraint::Kind::kMaxDist:
      s << "maxdist " << c.i + 1 << " " << c.j + 1 << " " << c.distance << (c.toggleable ? " toggleable" : "");
      break;
    case FingerConstraint::Kind::kMinDist:
      s << "mindist " << c.i + 1 << " " << c.j + 1 << " " << c.distance << " pieces=" << c.pieces;
      break;
    case FingerConstraint::Kind::kBetween:
      s << "between " << c.i + 1 << " " << c.j + 1 << " " << c.k + 1 << " " << c.ratio;
      break;
  }
  return s.str();
}

void validate_constraint(const FingerConstraint& c, int fingers) {
  const std::string name = "constraint '" + to_string(c) + "'";
  auto finger_ok = [&](int f) { return f >= 0 && f < fingers; };
  if (!finger_ok(c.i) || !finger_ok(c.j) || c.i == c.j)
    throw InputError(name + ": fingers must be different numbers from 1 to " + std::to_string(fingers));
  if (c.kind == FingerConstraint::Kind::kBetween) {
    if (!finger_ok(c.k) || c.k == c.i || c.k == c.j)
      throw InputError(name + ": the finger on the segment must be a third number from 1 to " +
                       std::to_string(fingers));
    if (!(c.ratio > 0.0 && c.ratio < 1.0)) throw InputError(name + ": the ratio must be strictly between 0 and 1");
    if (c.toggleable) throw InputError(name + ": only maxdist constraints can be toggleable");
    return;
  }
  if (!std::isfinite(c.distance) || !(c.distance > 0.0))
    throw InputError(name + ": the distance must be a positive finite number");
  if (c.kind == FingerConstraint::Kind::kMinDist) {
    if (c.toggleable) throw InputError(name + ": only maxdist constraints can be toggleable");
    if (c.pieces < 3 || c.pieces > 64) throw InputError(name + ": pieces must be from 3 to 64");
  }
}

double constraint_violation(const FingerConstraint& c, const Eigen::Ref<const Eigen::MatrixXd>& x) {
  switch (c.kind) {
    case FingerConstraint::Kind::kMaxDist:
      return (x.col(c.i) - x.col(c.j)).norm() - c.distance;
    case FingerConstraint::Kind::kMinDist:
      return c.distance - (x.col(c.i) - x.col(c.j)).norm();
    case FingerConstraint::Kind::kBetween:
      return (x.col(c.k) - (1.0 - c.ratio) * x.col(c.i) - c.ratio * x.col(c.j)).norm();
  }
  return 0.0;
}

MinDistPieces mindist_pieces(int dimension, double distance, int pieces) {
  MinDistPieces out;
  if (dimension == 2) {
    if (pieces < 3 || pieces > 64) throw InputError("mindist: pieces must be from 3 to 64 in 2D");
    // The regular N-gon with vertices on the circle of radius r: its edges are
    // at distance r cos(pi/N) from the centre; the outside of edge p is piece p.
    // Joining ring neighbours suffices: if Delta lies in pieces p and q (not
    // opposite), every normal m between n_p and n_q on the shorter arc is
    // a n_p + b n_q with a, b >= 0 and a + b >= |m| = 1, so
    // m . Delta >= (a + b) offset >= offset: Delta lies in every piece between,
    // a chain of neighbour intersections that all contain it.
    for (int p = 0; p < pieces; ++p) {
      const double a = 2.0 * std::numbers::pi * (p + 0.5) / pieces;
      Eigen::VectorXd n(2);
      n << std::cos(a), std::sin(a);
      out.normals.push_back(n);
      out.adjacent.emplace_back(std::min(p, (p + 1) % pieces), std::max(p, (p + 1) % pieces));
      out.negated.push_back(pieces % 2 == 0 ? (p + pieces / 2) % pieces : -1);
    }
    out.offset = distance * std::cos(std::numbers::pi / pieces);
    return out;
  }
  if (dimension != 3) throw InputError("mindist: dimension must be 2 or 3");
  if (pieces != 12) throw InputError("mindist: in 3D the pieces are the dodecahedron's 12 faces (pieces=12)");
  // Dodecahedron face normals = icosahedron vertices (0, +-1, +-phi) cyclic.
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  for (int axis = 0; axis < 3; ++axis)
    for (int s1 : {1, -1})
      for (int s2 : {1, -1}) {
        Eigen::VectorXd n = Eigen::VectorXd::Zero(3);
        n((axis + 1) % 3) = s1;
        n((axis + 2) % 3) = s2 * phi;
        out.normals.push_back(n.normalized());
      }
  for (int p = 0; p < 12; ++p) {
    out.negated.push_back(-1);
    for (int q = 0; q < 12; ++q)
      if (out.normals[p].dot(out.normals[q]) < -1.0 + 1e-12) out.negated[p] = q;
    for (int q = p + 1; q < 12; ++q)
      if (out.normals[p].dot(out.normals[q]) > -1.0 + 1e-12) out.adjacent.emplace_back(p, q);
  }
  // inradius / circumradius of the regular dodecahedron: sqrt((5 + 2 sqrt 5) / 15) / ... = 0.79465447...
  out.offset = distance * std::sqrt((5.0 + 2.0 * std::sqrt(5.0)) / 15.0);
  return out;
}

Eigen::Vector3d hinge_axis_point(const Eigen::Vector3d& xi, const Eigen::Vector3d& xj, const Eigen::Vector3d& xk,
                                 double h) {
  const Eigen::Vector3d u = xi - xj, v = xk - xj;
  Eigen::Vector3d axis = u.cross(v);
  if (axis.norm() <= 1e-12 * std::max(1.0, u.norm() * v.norm())) {
    // Parallel links: the first crossed with its least coordinate axis.
    Eigen::Index least = 0;
    u.cwiseAbs().minCoeff(&least);
    axis = u.cross(Eigen::Vector3d::Unit(least));
  }
  return xj + h * axis.normalized();
}

}  // namespace caging

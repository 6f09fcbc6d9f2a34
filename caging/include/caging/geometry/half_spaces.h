#pragma once
#include <cmath>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace caging {

/// A convex polytope {x : normals[k] . x <= offsets[k]}: the one
/// H-representation of the geometry (cells, covers, the solvers' regions;
/// the solvers' dense form is to_hpolytope, solvers/convex_solver.h).
template <int D>
struct HalfSpaces {
  std::vector<Eigen::Matrix<double, D, 1>> normals;
  std::vector<double> offsets;
};

/// The box [-h, h]^D: rows +e_k and -e_k for k = 0, ..., D - 1, offsets h.
template <int D>
[[nodiscard]] HalfSpaces<D> box_half_spaces(double h) {
  HalfSpaces<D> box;
  for (int k = 0; k < D; ++k)
    for (double sign : {1.0, -1.0}) {
      Eigen::Matrix<double, D, 1> u = Eigen::Matrix<double, D, 1>::Zero();
      u(k) = sign;
      box.normals.push_back(u);
      box.offsets.push_back(h);
    }
  return box;
}

/// The rows of p, in order, a row dropped when an earlier kept one equals it
/// within `tolerance` in every coordinate and the offset (0: exactly equal).
template <int D>
[[nodiscard]] HalfSpaces<D> without_duplicate_rows(const HalfSpaces<D>& p, double tolerance) {
  HalfSpaces<D> out;
  for (std::size_t k = 0; k < p.normals.size(); ++k) {
    bool seen = false;
    for (std::size_t j = 0; j < out.normals.size() && !seen; ++j)
      seen = (out.normals[j] - p.normals[k]).cwiseAbs().maxCoeff() <= tolerance &&
             std::abs(out.offsets[j] - p.offsets[k]) <= tolerance;
    if (!seen) {
      out.normals.push_back(p.normals[k]);
      out.offsets.push_back(p.offsets[k]);
    }
  }
  return out;
}

/// The intersection of two polytopes: a's rows, then b's, repeated rows
/// (within `tolerance`, as in without_duplicate_rows) once.
template <int D>
[[nodiscard]] HalfSpaces<D> stacked(const HalfSpaces<D>& a, const HalfSpaces<D>& b, double tolerance) {
  HalfSpaces<D> out = a;
  out.normals.insert(out.normals.end(), b.normals.begin(), b.normals.end());
  out.offsets.insert(out.offsets.end(), b.offsets.begin(), b.offsets.end());
  return without_duplicate_rows(out, tolerance);
}

}  // namespace caging

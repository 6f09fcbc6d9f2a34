#pragma once
// A robust cage's claim (thesis chapter VIII): fingers that keep the
// formation o within a deformation tolerance never let the object go.
#include "caging/solvers/deformation.h"

namespace caging::validation {

/// The measure a robust cage keeps: delta_p(x) = min over rigid motions g of
/// ||x - g(o)||_p (caging::deformation_exact). With it in a CageSpec the
/// critical value is the tolerance t, and within tolerance every commanded
/// formation has delta_p <= t (1 - margin). 2D: `formation`; 3D:
/// `formation_3d`, turning about its fixed axis only (section 8.7).
struct DeformationTolerance {
  Formation formation;
  DeformationNorm norm = DeformationNorm::kTwo;
  AxisFormation formation_3d;
};

}  // namespace caging::validation

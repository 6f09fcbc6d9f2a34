#pragma once
// 2D figures in the style of the thesis (Cairo): the object shaded, the
// regions the fingers may occupy in a solution set outlined, placements as
// dots, an escape path as polylines, and a caption.
#include <string>
#include <vector>

#include "caging/roadmaps/two_finger.h"
#include "caging/geometry/object.h"
#include "caging/reports/finger_regions.h"
#include "caging/reports/image.h"

namespace caging::reports {

/// The map from the object's frame to pixels: uniform scale, +y up.
struct PlotView {
  int width = 640;
  int height = 480;
  Vec2 centre = Vec2::Zero();  ///< world point at the picture's centre
  double scale = 1.0;          ///< pixels per unit
  [[nodiscard]] Vec2 to_pixel(const Vec2& p) const;
};

/// A view that shows the object and `extra` points whole, with a margin of
/// `margin` (fraction of the picture) on every side. Throws
/// std::invalid_argument for a 3D object or a size below 16 pixels.
[[nodiscard]] PlotView fit_view(const Object& object, const std::vector<Vec2>& extra, int width, int height,
                                double margin = 0.06);

/// A labelled placement.
struct PlotPlacement {
  Placement fingers;
  std::string label;  ///< drawn beside the first finger (may be empty)
};

/// A finger's place in a formation (Figures 8.5-8.7): a cross, and a circle
/// of `radius` about it when > 0 (how far the finger may drift on its own).
struct PlotCross {
  Vec2 at = Vec2::Zero();
  double radius = 0.0;
};

struct PlotFigure {
  std::string caption;                   ///< top-left text (e.g. the critical value)
  std::vector<FingerRegion> regions;     ///< one per finger (may be empty)
  std::vector<PlotPlacement> placements; ///< dots, one colour per finger
  std::vector<Placement> path;           ///< escape path (each finger's polyline); may be empty
  std::vector<PlotCross> crosses;        ///< a formation, one cross per finger (finger k's colour)
};

/// Draws the figure. Finger k's colour is the same in regions, dots and paths.
[[nodiscard]] Image plot_figure(const Object& object, const PlotFigure& figure, const PlotView& view);

/// The colour of finger k (RGB in [0, 1]), shared by every picture.
[[nodiscard]] std::array<double, 3> finger_colour(int k);
/// The object's fill colour in the plots.
[[nodiscard]] std::array<double, 3> object_colour();

}  // namespace caging::reports

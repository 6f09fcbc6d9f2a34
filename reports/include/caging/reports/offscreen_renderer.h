#pragma once
// MuJoCo's renderer on an OSMesa (software) context: pictures of MJCF scenes
// with no display and no GPU. The process must link no libGL or libEGL (see
// reports/CMakeLists.txt).
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "caging/geometry/object.h"
#include "caging/reports/image.h"

namespace caging::reports {

/// MuJoCo's free camera: it looks at `lookat` from `distance` away, at
/// `azimuth` (degrees about +z) and
/// `elevation` (degrees; -90 looks straight down with +x to the right and +y up).
struct Camera {
  Vec3 lookat = Vec3::Zero();
  double distance = 10.0;
  double azimuth = 90.0;
  double elevation = -90.0;
};

/// Colours and sizes the renderer adds to a scene.
struct RenderStyle {
  double fovy = 45.0;                              ///< vertical field of view, degrees
  Eigen::Vector3d background{0.96, 0.96, 0.96};    ///< uniform sky box
  int multisamples = 4;                            ///< offscreen MSAA (0: none)
};

/// The MJCF with a <visual> block (offscreen size, field of view, no
/// shadows), a uniform sky box and a light added after the <mujoco> tag.
/// Throws std::invalid_argument when the text has no <mujoco> element or
/// already has a <visual> block.
[[nodiscard]] std::string prepare_for_rendering(const std::string& mjcf, int width, int height,
                                                const RenderStyle& style = {});

/// One model, one OSMesa context, one picture size. Not thread-safe.
class OffscreenRenderer {
 public:
  /// Loads `mjcf` (passed through prepare_for_rendering) and makes the
  /// context. Throws std::invalid_argument for a bad size, std::runtime_error
  /// when MuJoCo cannot load the model or OSMesa/MuJoCo cannot make the context.
  OffscreenRenderer(const std::string& mjcf, int width, int height, const RenderStyle& style = {});
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  [[nodiscard]] int width() const;
  [[nodiscard]] int height() const;
  [[nodiscard]] int qpos_size() const;
  [[nodiscard]] int mocap_count() const;
  /// The model's joint positions (size qpos_size()); throws std::invalid_argument otherwise.
  void set_qpos(const std::vector<double>& qpos);
  void set_mocap_position(int mocap, const Vec3& position);
  /// Renders the current state (after mj_forward) and reads the pixels;
  /// `label` is drawn in the top-left corner when not empty.
  [[nodiscard]] Image render(const Camera& camera, const std::string& label = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace caging::reports

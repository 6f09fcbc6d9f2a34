#include "caging/reports/scene_views.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "caging/validation/geometry.h"
#include "caging/validation/mjcf_text.h"

namespace caging::reports {
namespace {

constexpr int kDigits = 9;  // enough for a picture
std::string num(double v) { return validation::mjcf_number(v, kDigits); }
std::string vec(const Vec3& v) { return validation::mjcf_vector(v, kDigits); }
Vec3 lift(const Eigen::VectorXd& p) { return Vec3(p[0], p[1], p.size() > 2 ? p[2] : 0.0); }

constexpr const char* kObjectRgba = "rgba=\"0.8 0.6 0.3 1\"";  // the validation scene's object colour
constexpr const char* kObjectRgbaTranslucent = "rgba=\"0.8 0.6 0.3 0.5\"";
const char* kFingerColour[] = {"0.15 0.35 0.85 1", "0.85 0.15 0.35 1", "0.15 0.65 0.3 1", "0.6 0.3 0.8 1"};

}  // namespace

Camera framing_camera(int dimension, const Vec3& centre, double radius, int width, int height, double fovy) {
  const double half = std::tan(0.5 * fovy * M_PI / 180.0);
  const double aspect = static_cast<double>(width) / height;
  // The ball must fit the shorter of the two half-extents of the view.
  const double fit = half * std::min(1.0, aspect);
  Camera c;
  c.lookat = centre;
  if (dimension == 2) {
    c.azimuth = 90.0;
    c.elevation = -90.0;
    c.distance = radius / fit + radius;  // the near face of the prism sits above the plane
  } else {
    c.azimuth = 135.0;
    c.elevation = -35.0;
    c.distance = radius / std::sin(std::atan(fit));
  }
  return c;
}

std::string cage_view_mjcf(const Object& object, const Placement& fingers, const std::vector<Placement>& path,
                           double finger_radius) {
  return formation_view_mjcf(object, fingers, path, finger_radius, {});
}

std::string formation_view_mjcf(const Object& object, const Placement& fingers, const std::vector<Placement>& path,
                                double finger_radius, const FormationMarks& marks) {
  std::ostringstream x;
  x << "<mujoco model=\"caging_cage_view\">\n  <compiler angle=\"radian\" boundmass=\"1e-6\" boundinertia=\"1e-9\"/>\n";
  x << "  <asset>\n";
  const Vec3 shift = Vec3::Zero();
  int meshes = 0;
  if (object.dimension == 3) {
    x << "    <mesh name=\"object\" vertex=\"";
    for (std::size_t i = 0; i < object.mesh.vertices.size(); ++i) x << (i ? " " : "") << vec(object.mesh.vertices[i]);
    x << "\" face=\"";
    for (std::size_t i = 0; i < object.mesh.triangles.size(); ++i) {
      const auto& t = object.mesh.triangles[i];
      x << (i ? " " : "") << t[0] << " " << t[1] << " " << t[2];
    }
    x << "\"/>\n";
    meshes = 1;
  }
  validation::RigidBodyModel body;
  if (object.dimension == 2) {
    body = validation::make_rigid_body(object);
    for (std::size_t i = 0; i < body.pieces.size(); ++i) {
      x << "    <mesh name=\"piece" << i << "\" vertex=\"";
      for (std::size_t k = 0; k < body.pieces[i].vertices.size(); ++k)
        x << (k ? " " : "") << vec(body.pieces[i].vertices[k]);
      x << "\"/>\n";
    }
    meshes = static_cast<int>(body.pieces.size());
  }
  // A region's cell: its vertices only; MuJoCo draws their convex hull.
  for (std::size_t f = 0; f < marks.regions.size(); ++f)
    for (std::size_t c = 0; c < marks.regions[f].size() && c < static_cast<std::size_t>(kMaxRegionCells); ++c) {
      x << "    <mesh name=\"region" << f << "_" << c << "\" vertex=\"";
      for (std::size_t k = 0; k < marks.regions[f][c].size(); ++k) x << (k ? " " : "") << vec(marks.regions[f][c][k]);
      x << "\"/>\n";
    }
  x << "  </asset>\n  <worldbody>\n";
  if (object.dimension == 3) {
    x << "    <geom name=\"object\" type=\"mesh\" mesh=\"object\" pos=\"" << vec(shift)
      << "\" contype=\"0\" conaffinity=\"0\" rgba=\"0.8 0.6 0.3 0.55\"/>\n";
  } else {
    for (int i = 0; i < meshes; ++i)
      x << "    <geom name=\"piece" << i << "\" type=\"mesh\" mesh=\"piece" << i << "\" pos=\"" << vec(body.centroid)
        << "\" contype=\"0\" conaffinity=\"0\" rgba=\"0.8 0.6 0.3 1\"/>\n";
  }
  for (std::size_t f = 0; f < fingers.size(); ++f)
    x << "    <geom name=\"finger" << f + 1 << "\" type=\"sphere\" size=\"" << num(finger_radius) << "\" pos=\""
      << vec(lift(fingers[f])) << "\" contype=\"0\" conaffinity=\"0\" rgba=\"" << kFingerColour[f % 4] << "\"/>\n";
  for (std::size_t f = 0; f < marks.regions.size(); ++f)
    for (std::size_t c = 0; c < marks.regions[f].size() && c < static_cast<std::size_t>(kMaxRegionCells); ++c) {
      std::string rgba = kFingerColour[f % 4];
      rgba.replace(rgba.rfind(' ') + 1, std::string::npos, "0.18");
      x << "    <geom type=\"mesh\" mesh=\"region" << f << "_" << c << "\" contype=\"0\" conaffinity=\"0\" rgba=\""
        << rgba << "\"/>\n";
    }
  for (const Vec3& p : marks.formation)
    x << "    <geom type=\"sphere\" size=\"" << num(0.6 * finger_radius) << "\" pos=\"" << vec(p)
      << "\" contype=\"0\" conaffinity=\"0\" rgba=\"0.25 0.25 0.25 1\"/>\n";
  // Each finger's path, thinned to at most 300 segments per finger.
  if (path.size() >= 2) {
    const std::size_t stride = std::max<std::size_t>(1, (path.size() + 299) / 300);
    for (std::size_t f = 0; f < fingers.size(); ++f) {
      std::size_t prev = 0;
      for (std::size_t k = stride; prev + 1 < path.size(); k += stride) {
        const std::size_t next = std::min(k, path.size() - 1);
        const Vec3 a = lift(path[prev][f]), b = lift(path[next][f]);
        if ((b - a).norm() > 1e-9)
          x << "    <geom type=\"capsule\" size=\"" << num(0.35 * finger_radius) << "\" fromto=\"" << vec(a) << " "
            << vec(b) << "\" contype=\"0\" conaffinity=\"0\" rgba=\"" << kFingerColour[f % 4] << "\"/>\n";
        prev = next;
      }
    }
  }
  x << "  </worldbody>\n</mujoco>\n";
  return x.str();
}

// Brute force: the facet planes from vertex triples with every vertex on one
// side, then the points where three of those and the box's planes meet and
// that satisfy all of them.
std::vector<Vec3> clip_convex_cell(const std::vector<Vec3>& cell, const Eigen::AlignedBox3d& box) {
  if (cell.empty() || std::all_of(cell.begin(), cell.end(), [&](const Vec3& v) { return box.contains(v); }))
    return cell;
  const double size = box.diagonal().norm();
  const double eps = 1e-9 * size;
  std::vector<std::pair<Vec3, double>> planes;  // n . x <= d
  const std::size_t n = cell.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      for (std::size_t k = j + 1; k < n; ++k) {
        Vec3 normal = (cell[j] - cell[i]).cross(cell[k] - cell[i]);
        if (normal.norm() < 1e-12 * size * size) continue;
        normal.normalize();
        double lo = 0.0, hi = 0.0;
        for (const auto& v : cell) lo = std::min(lo, normal.dot(v - cell[i])), hi = std::max(hi, normal.dot(v - cell[i]));
        if (hi > eps && lo < -eps) continue;  // vertices on both sides: not a facet
        if (hi > eps) normal = -normal;
        const double d = normal.dot(cell[i]);
        // A facet of more than three vertices, once.
        if (std::none_of(planes.begin(), planes.end(), [&](const auto& p) {
              return (p.first - normal).norm() < 1e-9 && std::abs(p.second - d) <= eps;
            }))
          planes.emplace_back(normal, d);
      }
  for (int a = 0; a < 3; ++a) {
    planes.emplace_back(Vec3::Unit(a), box.max()(a));
    planes.emplace_back(-Vec3::Unit(a), -box.min()(a));
  }
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < planes.size(); ++i)
    for (std::size_t j = i + 1; j < planes.size(); ++j)
      for (std::size_t k = j + 1; k < planes.size(); ++k) {
        Eigen::Matrix3d A;
        A << planes[i].first.transpose(), planes[j].first.transpose(), planes[k].first.transpose();
        const Eigen::FullPivLU<Eigen::Matrix3d> lu(A);
        if (!lu.isInvertible()) continue;
        const Vec3 x = lu.solve(Vec3(planes[i].second, planes[j].second, planes[k].second));
        if (std::all_of(planes.begin(), planes.end(), [&](const auto& p) { return p.first.dot(x) <= p.second + eps; }))
          if (std::none_of(out.begin(), out.end(), [&](const Vec3& y) { return (x - y).norm() <= eps; }))
            out.push_back(x);  // a vertex where more than three planes meet, once
      }
  Eigen::AlignedBox3d extent;
  for (const auto& v : out) extent.extend(v);
  if (out.size() < 4 || extent.sizes().minCoeff() < 1e-6 * size) return {};
  return out;
}


std::vector<double> validation_qpos(const validation::RigidBodyModel& body, const validation::TrialFrame& frame) {
  if (body.dimension == 2) {
    const Eigen::Matrix3d& R = frame.rotation;
    return {frame.position.x() - body.centroid.x(), frame.position.y() - body.centroid.y(), std::atan2(R(1, 0), R(0, 0))};
  }
  const Eigen::Quaterniond q(frame.rotation);
  return {frame.position.x(), frame.position.y(), frame.position.z(), q.w(), q.x(), q.y(), q.z()};
}

namespace {

// The physics scene with a translucent halo around each finger sphere (the
// spheres are 2 % of the object's size, too small to find in a picture).
// The halo is drawn only: the picture's model is never simulated.
std::string with_finger_halos(const validation::Validation& v) {
  std::string mjcf = v.mjcf();
  const double halo = std::max(4.0 * v.setup().finger_radius, 0.05 * v.setup().circumradius);
  for (int f = 0; f < 2; ++f) {
    const std::string tag = "<body name=\"finger" + std::to_string(f + 1) + "\"";
    const auto at = mjcf.find(tag);
    if (at == std::string::npos) throw std::runtime_error("snapshot: the physics scene has no " + tag);
    const auto end = mjcf.find('>', at);
    mjcf.insert(end + 1, "<geom type=\"sphere\" size=\"" + num(halo) +
                             "\" contype=\"0\" conaffinity=\"0\" mass=\"0\" rgba=\"" +
                             std::string
                             (f == 0 ? "0.15 0.35 0.85 0.3" : "0.85 0.15 0.35 0.3") + "\"/>");
  }
  // 3D: a translucent object, so fingers inside it (a cavity, a hole) show.
  if (v.setup().dimension == 3)
    for (std::size_t at = 0; (at = mjcf.find(kObjectRgba, at)) != std::string::npos; at += std::strlen(kObjectRgba))
      mjcf.replace(at, std::strlen(kObjectRgba), kObjectRgbaTranslucent);
  return mjcf;
}

struct TrialCamera {
  OffscreenRenderer renderer;
  Camera camera;
  TrialCamera(const validation::Validation& v, int width, int height)
      : renderer(with_finger_halos(v), width, height) {
    // The view holds the object's circumscribed ball with room to move.
    camera = framing_camera(v.setup().dimension, v.body().centroid, 1.4 * v.setup().circumradius, width, height);
  }
  Snapshot shoot(const validation::Validation& v, const validation::TrialFrame& f, const std::string& what) {
    renderer.set_qpos(validation_qpos(v.body(), f));
    renderer.set_mocap_position(0, f.finger1);
    renderer.set_mocap_position(1, f.finger2);
    char label[128];
    std::snprintf(label, sizeof label, "%s  t = %.2f s", what.c_str(), f.time);
    return {what, f.time, renderer.render(camera, label)};
  }
};

const validation::TrialFrame& frame_near(const std::vector<validation::TrialFrame>& frames, double t) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < frames.size(); ++i)
    if (std::abs(frames[i].time - t) < std::abs(frames[best].time - t)) best = i;
  return frames[best];
}

}  // namespace

std::vector<Snapshot> trial_snapshots(const validation::Validation& v, int trial, int width, int height,
                                      validation::TrialResult& result) {
  std::vector<validation::TrialFrame> frames;
  result = v.record_trial(trial, 0.01, frames);
  TrialCamera cam(v, width, height);
  std::vector<Snapshot> out;
  out.push_back(cam.shoot(v, frames.front(), "start"));
  const double end = frames.back().time;
  out.push_back(cam.shoot(v, frame_near(frames, 0.5 * end), result.escaped ? "escaping" : "shaking"));
  out.push_back(cam.shoot(v, frames.back(), result.escaped ? "escape" : result.invalid ? "invalid" : "end"));
  return out;
}

std::vector<Snapshot> trial_frames(const validation::Validation& v, int trial, int count, int width, int height) {
  if (count < 2) throw std::invalid_argument("trial_frames: count must be >= 2");
  std::vector<validation::TrialFrame> frames;
  (void)v.record_trial(trial, 0.01, frames);
  TrialCamera cam(v, width, height);
  std::vector<Snapshot> out;
  const double end = frames.back().time;
  for (int i = 0; i < count; ++i) out.push_back(cam.shoot(v, frame_near(frames, end * i / (count - 1)), "frame"));
  return out;
}

}  // namespace caging::reports

#include "caging/importers/mjcf_body.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <memory>
#include <mutex>
#include <stdexcept>

#include <Eigen/Geometry>

#include "caging/geometry/geodesic_sphere.h"
#include "caging/geometry/loaders.h"
#include "caging/geometry/mesh_booleans.h"
#include "caging/geometry/pieces.h"
#include "caging/support/error.h"

namespace caging {
namespace {

[[noreturn]] void throwing_mujoco_error(const char* message) {
  // MuJoCo would end the process; its C frames carry unwind tables on x86-64.
  throw std::runtime_error(message);
}

void install_error_handler() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (!mju_user_error) mju_user_error = throwing_mujoco_error;
  });
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;

ModelPtr load_model(const std::string& path) {
  (void)read_input_file(path);  // exists, a regular file, not empty, not absurdly large: said as for any object
  install_error_handler();
  char error[1024] = "";
  mjModel* m = nullptr;
  try {
    m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  } catch (const std::runtime_error& e) {
    throw_input_error(path, std::string("MuJoCo: ") + e.what());
  }
  if (!m) throw_input_error(path, std::string("MuJoCo: ") + (error[0] ? error : "the model does not load"));
  return ModelPtr(m);
}

std::string name_of(const mjModel* m, mjtObj type, int id) {
  const char* n = mj_id2name(m, type, id);
  return n && n[0] ? std::string(n) : std::string();
}

std::string body_list(const mjModel* m) {
  std::string out;
  for (int b = 1; b < m->nbody && b <= 20; ++b) {
    const std::string n = name_of(m, mjOBJ_BODY, b);
    // Appended: GCC 12 warns -Wrestrict (falsely) on a + chain here.
    if (!out.empty()) out.append(", ");
    if (n.empty()) out.append("#").append(std::to_string(b));
    else out.append("'").append(n).append("'");
  }
  if (m->nbody > 21) out += ", ...";
  return out.empty() ? "none but the world" : out;
}

const char* type_name(int type) {
  switch (type) {
    case mjGEOM_PLANE: return "plane";
    case mjGEOM_HFIELD: return "height field";
    case mjGEOM_SPHERE: return "sphere";
    case mjGEOM_CAPSULE: return "capsule";
    case mjGEOM_ELLIPSOID: return "ellipsoid";
    case mjGEOM_CYLINDER: return "cylinder";
    case mjGEOM_BOX: return "box";
    case mjGEOM_MESH: return "mesh";
    default: return "unknown";
  }
}

// A closed mesh in the geom's frame, and whether it is the geom exactly.
struct GeomMesh {
  TriangleMesh inner;  ///< inside the geom
  TriangleMesh outer;  ///< containing it (== inner when exact)
  bool exact = true;
};

TriangleMesh box_mesh(const Vec3& half) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back((i & 1) ? half.x() : -half.x(), (i & 2) ? half.y() : -half.y(),
                            (i & 4) ? half.z() : -half.z());
  m.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                 {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return m;
}

// The distance from the centre to the nearest face plane of the unit geodesic
// polyhedron: scaling it by 1 / inradius makes it contain the unit ball.
double inradius(const GeodesicSphere& g) {
  double r = 1.0;
  for (const auto& t : g.triangles) {
    const Vec3& a = g.directions[t[0]];
    const Vec3 n = (g.directions[t[1]] - a).cross(g.directions[t[2]] - a).normalized();
    r = std::min(r, std::abs(n.dot(a)));
  }
  return r;
}

// The polytopes of curved geoms in their k-th orientation: the ball's
// directions turned about an oblique axis, the cylinder's prism about its own
// axis. Every orientation is inscribed (and circumscribed) as well, so any of
// them is conservative; another one changes how the pieces' faces cross where
// the first gives a union that rounds badly or bounds that touch.
struct Orientation {
  GeodesicSphere ball;
  double cylinder_phase = 0.0;  ///< radians about the cylinder's axis
};

Orientation orientation(const GeodesicSphere& ball, int attempt, int sides) {
  constexpr double kFraction = 0.6180339887498949;  // golden: never back to a previous orientation
  Orientation o;
  o.ball = ball;
  const Eigen::AngleAxisd turn(attempt * kFraction, Vec3(1, 2, 3).normalized());
  for (auto& d : o.ball.directions) d = turn * d;
  o.cylinder_phase = attempt * kFraction * 2 * M_PI / sides;
  return o;
}

// How much curved geoms' inscribed polytopes shrink in the inner bound, and
// exact geoms grow in the outer one (when the body has curved geoms),
// relative to their size: a box face and a cylinder's cap in one plane (as
// models place them, up to the rounding of their quaternions) would
// otherwise cross in slivers that TetGen cannot mesh between the bounds.
constexpr double kSeparation = 1e-4;

// Points of a curved convex geom, inscribed (shrunk by kSeparation) or circumscribed.
std::vector<Vec3> curved_points(int type, const double* size, const Orientation& turned, double ball_out, int sides,
                                bool outer) {
  const GeodesicSphere& ball = turned.ball;
  std::vector<Vec3> p;
  const double s = outer ? 1.0 / ball_out : 1.0 - kSeparation;
  switch (type) {
    case mjGEOM_SPHERE:
      for (const auto& d : ball.directions) p.push_back(size[0] * s * d);
      break;
    case mjGEOM_ELLIPSOID:
      for (const auto& d : ball.directions) p.emplace_back(size[0] * s * d.x(), size[1] * s * d.y(), size[2] * s * d.z());
      break;
    case mjGEOM_CAPSULE:  // a segment along z, of half-length size[1], grown by a ball
      for (const double z : {-size[1] * (outer ? 1.0 : s), size[1] * (outer ? 1.0 : s)})
        for (const auto& d : ball.directions) p.push_back(size[0] * s * d + Vec3(0, 0, z));
      break;
    case mjGEOM_CYLINDER: {  // radius size[0], half-height size[1], along z
      // The outer prism is taller by its radial margin too: with caps in the
      // planes of the inner prism's, the bounds would touch over the caps in
      // different triangulations once united with other geoms (refused).
      const double r = outer ? size[0] / std::cos(M_PI / sides) : (1.0 - kSeparation) * size[0];
      const double h = outer ? size[1] + (r - size[0]) : (1.0 - kSeparation) * size[1];
      for (const double z : {-h, h})
        for (int k = 0; k < sides; ++k) {
          const double angle = 2 * M_PI * k / sides + turned.cylinder_phase;
          p.emplace_back(r * std::cos(angle), r * std::sin(angle), z);
        }
      break;
    }
    default:
      break;
  }
  return p;
}

GeomMesh geom_mesh(const mjModel* m, int g, const std::string& path, const std::string& what,
                   const MjcfBodyOptions& options, const Orientation& turned, double ball_out) {
  const int type = m->geom_type[g];
  const double* size = m->geom_size + 3 * g;
  GeomMesh out;
  switch (type) {
    case mjGEOM_BOX:
      out.inner = out.outer = box_mesh(Vec3(size[0], size[1], size[2]));
      return out;
    case mjGEOM_MESH: {
      const int id = m->geom_dataid[g];
      const int v0 = m->mesh_vertadr[id], nv = m->mesh_vertnum[id];
      const int f0 = m->mesh_faceadr[id], nf = m->mesh_facenum[id];
      for (int v = 0; v < nv; ++v)
        out.inner.vertices.emplace_back(m->mesh_vert[3 * (v0 + v)], m->mesh_vert[3 * (v0 + v) + 1],
                                        m->mesh_vert[3 * (v0 + v) + 2]);
      for (int f = 0; f < nf; ++f)
        out.inner.triangles.push_back(
            {m->mesh_face[3 * (f0 + f)], m->mesh_face[3 * (f0 + f) + 1], m->mesh_face[3 * (f0 + f) + 2]});
      out.outer = out.inner;
      return out;
    }
    case mjGEOM_SPHERE:
    case mjGEOM_CAPSULE:
    case mjGEOM_ELLIPSOID:
    case mjGEOM_CYLINDER:
      out.exact = false;
      out.inner = internal::convex_hull_mesh(curved_points(type, size, turned, ball_out, options.sides, false), what);
      out.outer = internal::convex_hull_mesh(curved_points(type, size, turned, ball_out, options.sides, true), what);
      return out;
    default:
      throw_input_error(path, what + " is a " + type_name(type) +
                                  ", which bounds no volume: only boxes, spheres, capsules, cylinders, ellipsoids and "
                                  "meshes can be caged");
  }
}

// An exact geom's outer bound when the body also has curved geoms: a little
// larger, so that the inner and outer bounds do not touch (the tetrahedral
// mesh between them could not follow the different triangulations of the two
// unions). Boxes grow by kSeparation of their size; a mesh becomes its convex
// hull scaled by as much about its centroid.
TriangleMesh grown_outer(int type, const double* size, const TriangleMesh& exact, const std::string& what) {
  if (type == mjGEOM_BOX) {
    const double grow = kSeparation * std::max({size[0], size[1], size[2]});
    return box_mesh(Vec3(size[0] + grow, size[1] + grow, size[2] + grow));
  }
  Vec3 centroid = Vec3::Zero();
  for (const auto& v : exact.vertices) centroid += v;
  centroid /= static_cast<double>(exact.vertices.size());
  std::vector<Vec3> scaled;
  for (const auto& v : exact.vertices) scaled.push_back(centroid + (1.0 + kSeparation) * (v - centroid));
  return internal::convex_hull_mesh(scaled, what);
}

// Appends a mesh in the geom's frame to the body-frame vertex array as a piece.
void add_piece(const TriangleMesh& local, const Eigen::Isometry3d& to_body, const std::string& name,
               std::vector<Vec3>& vertices, std::vector<MeshPiece>& pieces) {
  MeshPiece piece;
  piece.name = name;
  const int base = static_cast<int>(vertices.size());
  for (const auto& v : local.vertices) vertices.push_back(to_body * v);
  for (const auto& t : local.triangles) piece.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  pieces.push_back(std::move(piece));
}

// The body's object with the curved geoms' polytopes in one orientation.
MjcfBody body_at(const mjModel* m, const std::vector<int>& geoms, const std::string& path, const std::string& body,
                 const MjcfBodyOptions& options, const Orientation& turned, double ball_out, bool curved) {
  MjcfBody out;
  out.name = body;
  std::vector<Vec3> inner_vertices, outer_vertices;
  std::vector<MeshPiece> inner_pieces, outer_pieces;
  for (const int g : geoms) {
    const std::string geom_name = name_of(m, mjOBJ_GEOM, g);
    std::string what = "geom ";  // appended: GCC 12 warns -Wrestrict (falsely) on a + chain here
    if (geom_name.empty()) what.append("#").append(std::to_string(g));
    else what.append("'").append(geom_name).append("'");
    what.append(" (").append(type_name(m->geom_type[g])).append(")");
    GeomMesh local = geom_mesh(m, g, path, what, options, turned, ball_out);
    if (curved && local.exact) local.outer = grown_outer(m->geom_type[g], m->geom_size + 3 * g, local.inner, what);
    const double* q = m->geom_quat + 4 * g;
    Eigen::Isometry3d to_body = Eigen::Isometry3d::Identity();
    to_body.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
    to_body.translation() = Vec3(m->geom_pos[3 * g], m->geom_pos[3 * g + 1], m->geom_pos[3 * g + 2]);
    add_piece(local.inner, to_body, what, inner_vertices, inner_pieces);
    add_piece(local.outer, to_body, what, outer_vertices, outer_pieces);
    if (m->geom_type[g] == mjGEOM_MESH)
      out.notes.push_back(what + ": caged as the mesh itself (MuJoCo's contacts use its convex hull)");
    ++out.geoms;
  }
  out.exact = !curved;
  const std::string source = path + "#" + body;
  out.bounds.inner = join_mesh_pieces(inner_vertices, inner_pieces, source, "geom");
  if (out.exact) {
    out.bounds.outer = out.bounds.inner;
  } else {
    out.bounds.outer = join_mesh_pieces(outer_vertices, outer_pieces, source, "geom");
    out.notes.push_back("curved geoms stand as inscribed polytopes in the inner bound (" +
                        std::to_string(out.bounds.inner.mesh.triangles.size()) +
                        " triangles) and circumscribed ones in the outer bound (" +
                        std::to_string(out.bounds.outer.mesh.triangles.size()) +
                        " triangles): cages hold for the real geoms");
  }
  for (const auto& n : out.bounds.inner.notes) out.notes.push_back(n);
  return out;
}

}  // namespace

bool is_mjcf_file(const std::string& path) {
  auto ends_with = [&](const std::string& suffix) {
    if (path.size() < suffix.size()) return false;
    return std::equal(suffix.rbegin(), suffix.rend(), path.rbegin(),
                      [](char a, char b) { return a == std::tolower(static_cast<unsigned char>(b)); });
  };
  return ends_with(".xml") || ends_with(".mjcf");
}

MjcfBody load_mjcf_body(const std::string& path, const std::string& body, const MjcfBodyOptions& options) {
  if (options.sides < 3) throw InputError("MJCF: sides of a curved geom must be >= 3");
  const ModelPtr model = load_model(path);
  const mjModel* m = model.get();
  if (body.empty())
    throw_input_error(path, "a MuJoCo model holds several bodies: name the one to cage with --body (bodies: " +
                                body_list(m) + ")");
  const int b = mj_name2id(m, mjOBJ_BODY, body.c_str());
  if (b < 0) throw_input_error(path, "no body named '" + body + "' (bodies: " + body_list(m) + ")");

  std::vector<int> geoms;
  for (int g = 0; g < m->ngeom; ++g)
    if (m->geom_bodyid[g] == b && (m->geom_contype[g] != 0 || m->geom_conaffinity[g] != 0)) geoms.push_back(g);
  if (geoms.empty())
    throw_input_error(path, "body '" + body + "' has no collision geom (contype or conaffinity nonzero)");
  const bool curved = std::any_of(geoms.begin(), geoms.end(), [&](int g) {
    const int t = m->geom_type[g];
    return t == mjGEOM_SPHERE || t == mjGEOM_CAPSULE || t == mjGEOM_ELLIPSOID || t == mjGEOM_CYLINDER;
  });
  const GeodesicSphere ball = geodesic_sphere(options.sphere_subdivisions);
  const double ball_out = inradius(ball);
  // Curved geoms: up to kAttempts orientations of their polytopes, until the
  // unions round to closed meshes and the bounds nest without touching.
  constexpr int kAttempts = 4;
  for (int attempt = 0;; ++attempt) {
    try {
      MjcfBody out = body_at(m, geoms, path, body, options, orientation(ball, attempt, options.sides), ball_out,
                             curved);
      if (curved) validate_shape_bounds(out.bounds);
      if (attempt > 0)
        out.notes.push_back("the curved geoms' polytopes are turned (orientation " + std::to_string(attempt + 1) +
                            " of " + std::to_string(kAttempts) +
                            "): in the first their union did not round to a closed mesh nesting in the outer bound");
      return out;
    } catch (const InputError&) {
      if (!curved || attempt + 1 == kAttempts) throw;
    }
  }
}

}  // namespace caging

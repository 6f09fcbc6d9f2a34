// validate_mesh: closed, edge- and vertex-manifold, consistently oriented,
// non-self-intersecting triangle meshes of positive volume, no component inside
// another. Repairs: near-duplicate vertices merged, unreferenced vertices and
// degenerate faces dropped, inside-out components flipped (each with a note).
// Every value is checked finite and bounded before the first CGAL call.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/box_intersection_d.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <limits>
#include <functional>
#include <map>
#include <memory>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "caging/support/error.h"
#include "caging/support/progress.h"
#include "support/text.h"
#include "caging/geometry/loaders.h"

namespace caging {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = K::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point3>;

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[static_cast<std::size_t>(x)] != x) {
      parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
      x = parent[static_cast<std::size_t>(x)];
    }
    return x;
  }
  void unite(int a, int b) {  // the smaller index becomes the representative
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b)
      parent[static_cast<std::size_t>(b)] = a;
    else
      parent[static_cast<std::size_t>(a)] = b;
  }
};

struct EdgeUse {
  int a, b;  // a < b
  int triangle;
  bool forward;  // the triangle runs a -> b
  bool operator<(const EdgeUse& o) const { return std::tie(a, b, triangle) < std::tie(o.a, o.b, o.triangle); }
};

class Namer {
 public:
  Namer(const Object& object, const MeshSourceInfo& info) : object_(object), info_(info) {
    use_info_ = info.triangle_face.empty() || info.triangle_face.size() == object.mesh.triangles.size();
  }
  /// File face number of (original) triangle t.
  [[nodiscard]] long long face_number(std::size_t t) const {
    if (use_info_ && !info_.triangle_face.empty()) return info_.triangle_face[t];
    return static_cast<long long>(t);
  }
  [[nodiscard]] std::string face(std::size_t t) const {
    const long long f = face_number(t);
    std::string s = info_.face_word + " " + std::to_string(f);
    if (use_info_ && f >= 0 && static_cast<std::size_t>(f) < info_.face_position.size())
      s += " (" + info_.position_word + " " + std::to_string(info_.face_position[static_cast<std::size_t>(f)]) + ")";
    return s;
  }
  [[nodiscard]] std::string faces(std::size_t t, std::size_t u) const {
    return info_.face_word + "s " + std::to_string(face_number(t)) + " and " + std::to_string(face_number(u));
  }
  /// Vertex v (an index of the original vertex array) as the file numbers it.
  [[nodiscard]] std::string vertex(int v) const {
    if (info_.vertices_by_position) {
      const Vec3& p = object_.mesh.vertices[static_cast<std::size_t>(v)];
      return "(" + round_trip_number(p.x()) + ", " + round_trip_number(p.y()) + ", " + round_trip_number(p.z()) + ")";
    }
    return std::to_string(v + info_.vertex_base);
  }

 private:
  const Object& object_;
  const MeshSourceInfo& info_;
  bool use_info_ = true;
};

// What the stages of validate_mesh share: the input and its names, then the
// faces that remain (representative vertices) and the input face of each.
struct MeshCheck {
  const std::string& source;
  const std::vector<Vec3>& vertices;
  const MeshSourceInfo& info;
  const Namer& name;
  std::vector<std::array<int, 3>> tri;  // remaining triangles, representative vertex indices
  std::vector<std::size_t> origin;      // original triangle index of each remaining one
  std::string after_removal;            // for messages: the degenerate faces removed, if any

  [[nodiscard]] Point3 point(int v) const {
    const Vec3& p = vertices[static_cast<std::size_t>(v)];
    return Point3(p.x(), p.y(), p.z());
  }
  [[nodiscard]] std::string tface(int t) const { return name.face(origin[static_cast<std::size_t>(t)]); }
};

// Counts, values, indices (before anything is allocated or given to CGAL).
void check_counts_and_values(const MeshCheck& m, const std::vector<std::array<int, 3>>& input) {
  const auto& source = m.source;
  const auto& vertices = m.vertices;
  const auto& info = m.info;
  const auto& name = m.name;
  if (vertices.size() > kMaxInputVertices)
    throw_input_error(source, plural(vertices.size(), "vertex", "vertices") + ", above the limit of " +
                                  std::to_string(kMaxInputVertices));
  if (input.size() > kMaxInputFaces)
    throw_input_error(source, plural(input.size(), "triangle", "triangles") + ", above the limit of " +
                                  std::to_string(kMaxInputFaces));
  if (vertices.empty()) throw_input_error(source, "no vertices");
  if (input.empty()) throw_input_error(source, "no faces");
  for (std::size_t v = 0; v < vertices.size(); ++v) {
    for (int c = 0; c < 3; ++c) {
      const double x = vertices[v][c];
      const std::string what = "vertex " + name.vertex(static_cast<int>(v)) + " coordinate " + kAxisName[c];
      if (!std::isfinite(x)) {
        throw_input_error(source, (info.vertices_by_position ? "vertex " + std::to_string(v)
                                                             : "vertex " + name.vertex(static_cast<int>(v))) +
                                      " coordinate " + kAxisName[c] + " is not finite");
      }
      if (std::abs(x) > kMaxAbsCoordinate)
        throw_input_error(source, what + " is " + round_trip_number(x) + ", beyond the limit |" + kAxisName[c] + "| <= 1e12");
    }
  }
  const int nv = static_cast<int>(vertices.size());
  for (std::size_t t = 0; t < input.size(); ++t) {
    for (const int v : input[t]) {
      if (v < 0)
        throw_input_error(source, name.face(t) + " has negative vertex index " + std::to_string(v + info.vertex_base));
      if (v >= nv)
        throw_input_error(source, name.face(t) + " has vertex index " + std::to_string(v + info.vertex_base) +
                                      " out of range (" + plural(vertices.size(), "vertex", "vertices") + ")");
    }
  }
}

// The vertices after merging: each one's representative, and the counts the notes report.
struct MergedVertices {
  std::vector<int> rep;
  double tol = 0.0;  // the merging distance
  std::size_t exact_merged = 0;
  std::size_t near_merged = 0;
  std::size_t unreferenced = 0;
};

// The size of the object (referenced vertices only), then duplicate and
// near-duplicate vertices merged (grid of cell size tol).
MergedVertices merge_vertices(const MeshCheck& m, const std::vector<std::array<int, 3>>& input) {
  const auto& vertices = m.vertices;
  std::vector<char> referenced(vertices.size(), 0);
  for (const auto& t : input)
    for (const int v : t) referenced[static_cast<std::size_t>(v)] = 1;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  for (std::size_t v = 0; v < vertices.size(); ++v) {
    if (!referenced[v]) continue;
    lo = lo.cwiseMin(vertices[v]);
    hi = hi.cwiseMax(vertices[v]);
  }
  const double diagonal = (hi - lo).norm();
  if (!(diagonal >= kMinBoundingBoxExtent))
    throw_input_error(
        m.source, "object is too small: its bounding-box diagonal is " + round_trip_number(diagonal) + ", below the limit 1e-9");

  MergedVertices out;
  const double tol = out.tol = kMergeRelativeTolerance * diagonal;
  std::vector<std::array<std::int64_t, 3>> cell(vertices.size());
  std::vector<int> order;
  order.reserve(vertices.size());
  for (std::size_t v = 0; v < vertices.size(); ++v) {
    if (!referenced[v]) continue;
    for (int c = 0; c < 3; ++c)
      cell[v][static_cast<std::size_t>(c)] = static_cast<std::int64_t>(std::floor((vertices[v][c] - lo[c]) / tol));
    order.push_back(static_cast<int>(v));
  }
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return std::tie(cell[static_cast<std::size_t>(a)], a) < std::tie(cell[static_cast<std::size_t>(b)], b);
  });
  UnionFind merge(vertices.size());
  for (const int v : order) {
    const auto& c = cell[static_cast<std::size_t>(v)];
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const std::array<std::int64_t, 3> key{c[0] + dx, c[1] + dy, c[2] + dz};
          auto it = std::lower_bound(order.begin(), order.end(), key, [&](int a, const std::array<std::int64_t, 3>& k) {
            return cell[static_cast<std::size_t>(a)] < k;
          });
          for (; it != order.end() && cell[static_cast<std::size_t>(*it)] == key; ++it) {
            const int w = *it;
            if (w <= v) continue;
            if ((vertices[static_cast<std::size_t>(w)] - vertices[static_cast<std::size_t>(v)]).squaredNorm() <=
                tol * tol)
              merge.unite(v, w);
          }
        }
      }
    }
  }
  out.rep.resize(vertices.size());
  for (std::size_t v = 0; v < vertices.size(); ++v) {
    out.rep[v] = merge.find(static_cast<int>(v));
    if (!referenced[v])
      ++out.unreferenced;
    else if (out.rep[v] != static_cast<int>(v)) {
      if (vertices[v] == vertices[static_cast<std::size_t>(out.rep[v])])
        ++out.exact_merged;
      else
        ++out.near_merged;
    }
  }
  return out;
}

// Degenerate (zero-area) faces, exact: the others go to m.tri (with their
// input face in m.origin); returns the degenerate ones.
std::vector<std::size_t> drop_degenerate_faces(MeshCheck& m, const std::vector<std::array<int, 3>>& input,
                                               const std::vector<int>& rep) {
  std::vector<std::size_t> degenerate;
  for (std::size_t t = 0; t < input.size(); ++t) {
    const std::array<int, 3> r{rep[static_cast<std::size_t>(input[t][0])], rep[static_cast<std::size_t>(input[t][1])],
                               rep[static_cast<std::size_t>(input[t][2])]};
    if (r[0] == r[1] || r[1] == r[2] || r[0] == r[2] || CGAL::collinear(m.point(r[0]), m.point(r[1]), m.point(r[2]))) {
      degenerate.push_back(t);
      continue;
    }
    m.tri.push_back(r);
    m.origin.push_back(t);
  }
  if (m.tri.empty())
    throw_input_error(m.source, "all " + plural(input.size(), "face is", "faces are") + " degenerate (zero area)");
  m.after_removal = degenerate.empty()
                        ? std::string()
                        : " (after removing " + plural(degenerate.size(), "degenerate face", "degenerate faces") +
                              ", the first " + m.name.face(degenerate.front()) + ")";
  return degenerate;
}

// Duplicate faces (the same three vertices, either orientation): a face listed
// twice, or two coincident walls; named before they show up as non-manifold edges.
void check_duplicate_faces(const MeshCheck& m) {
  const auto& tri = m.tri;
  std::vector<std::pair<std::array<int, 3>, std::size_t>> keys;
  keys.reserve(tri.size());
  for (std::size_t t = 0; t < tri.size(); ++t) {
    std::array<int, 3> key = tri[t];
    std::sort(key.begin(), key.end());
    keys.emplace_back(key, t);
  }
  std::sort(keys.begin(), keys.end());
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    if (keys[i].first != keys[i + 1].first) continue;
    const std::size_t t = keys[i].second, u = keys[i + 1].second;
    const auto& a = tri[t];
    const auto& b = tri[u];
    // Same orientation: b is a rotation of a.
    const bool same =
        (a == b) || (a[0] == b[1] && a[1] == b[2] && a[2] == b[0]) || (a[0] == b[2] && a[1] == b[0] && a[2] == b[1]);
    throw_mesh_defect(m.source, "duplicate faces: " + m.name.face(m.origin[t]) + " and " + m.name.face(m.origin[u]) +
                                    " have the same 3 vertices " + m.name.vertex(a[0]) + ", " + m.name.vertex(a[1]) +
                                    " and " + m.name.vertex(a[2]) +
                                    (same ? "" : " (in opposite orientations: two coincident walls)") +
                                    m.after_removal);
  }
}

// The first edge shared by more than two faces: InputError.
void throw_nonmanifold_edge(const MeshCheck& m, const std::vector<EdgeUse>& uses, std::size_t at) {
  const EdgeUse& e = uses[at];
  std::size_t j = at;
  std::string list;
  std::vector<long long> numbers;
  while (j < uses.size() && uses[j].a == e.a && uses[j].b == e.b) {
    numbers.push_back(m.name.face_number(m.origin[static_cast<std::size_t>(uses[j].triangle)]));
    list += (j > at ? ", " : "") + std::to_string(numbers.back());
    ++j;
  }
  // Two triangles of one polygon face on the same edge: the polygon crosses itself.
  std::string crossing;
  std::sort(numbers.begin(), numbers.end());
  const auto twice = std::adjacent_find(numbers.begin(), numbers.end());
  if (twice != numbers.end())
    crossing = " (" + m.info.face_word + " " + std::to_string(*twice) +
               " is listed twice: it is a polygon whose edges cross, so its triangles overlap)";
  throw_mesh_defect(m.source, "non-manifold mesh: the edge between vertices " + m.name.vertex(e.a) + " and " +
                                  m.name.vertex(e.b) + " is shared by " + std::to_string(j - at) + " " +
                                  m.info.face_word + "s (" + list + "); an edge may have at most 2" + crossing);
}

// Edges: edge-manifold, closed, consistently oriented. Returns the edge uses, sorted.
std::vector<EdgeUse> check_edges(const MeshCheck& m) {
  const auto& tri = m.tri;
  std::vector<EdgeUse> uses;
  uses.reserve(3 * tri.size());
  for (std::size_t t = 0; t < tri.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int a = tri[t][static_cast<std::size_t>(k)];
      const int b = tri[t][static_cast<std::size_t>((k + 1) % 3)];
      uses.push_back({std::min(a, b), std::max(a, b), static_cast<int>(t), a < b});
    }
  }
  std::sort(uses.begin(), uses.end());
  std::size_t open_at = uses.size(), nonmanifold_at = uses.size(), flipped_at = uses.size();
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    while (j < uses.size() && uses[j].a == uses[i].a && uses[j].b == uses[i].b) ++j;
    const std::size_t count = j - i;
    if (count == 1 && open_at == uses.size()) open_at = i;
    if (count > 2 && nonmanifold_at == uses.size()) nonmanifold_at = i;
    if (count == 2 && uses[i].forward == uses[i + 1].forward && flipped_at == uses.size()) flipped_at = i;
    i = j;
  }
  if (nonmanifold_at != uses.size()) throw_nonmanifold_edge(m, uses, nonmanifold_at);
  if (open_at != uses.size()) {
    const EdgeUse& e = uses[open_at];
    throw_mesh_defect(m.source, "open mesh" + m.after_removal + ": the edge between vertices " + m.name.vertex(e.a) +
                                    " and " + m.name.vertex(e.b) + " belongs to only one face, " +
                                    m.tface(e.triangle) + " (a boundary edge; the surface must be closed)");
  }
  if (flipped_at != uses.size()) {
    const EdgeUse& e = uses[flipped_at];
    throw_mesh_defect(m.source, "inconsistent face orientation: " +
                                    m.name.faces(m.origin[static_cast<std::size_t>(uses[flipped_at].triangle)],
                                                 m.origin[static_cast<std::size_t>(uses[flipped_at + 1].triangle)]) +
                                    " run through their shared edge (vertices " + m.name.vertex(e.a) + " and " +
                                    m.name.vertex(e.b) + ") in the same direction" + m.after_removal);
  }
  return uses;
}

// Vertex manifoldness: the faces around a vertex form one fan.
void check_vertex_fans(const MeshCheck& m) {
  const auto& tri = m.tri;
  struct Corner {
    int v, from, to, triangle;
  };
  std::vector<Corner> corners;
  corners.reserve(3 * tri.size());
  for (std::size_t t = 0; t < tri.size(); ++t)
    for (int k = 0; k < 3; ++k)
      corners.push_back({tri[t][static_cast<std::size_t>(k)], tri[t][static_cast<std::size_t>((k + 1) % 3)],
                         tri[t][static_cast<std::size_t>((k + 2) % 3)], static_cast<int>(t)});
  std::sort(corners.begin(), corners.end(),
            [](const Corner& x, const Corner& y) { return std::tie(x.v, x.from) < std::tie(y.v, y.from); });
  std::vector<char> seen;
  for (std::size_t i = 0; i < corners.size();) {
    std::size_t j = i;
    while (j < corners.size() && corners[j].v == corners[i].v) ++j;
    // Closed and edge-manifold: "from -> to" is a permutation of the link; count its cycles.
    seen.assign(j - i, 0);
    int fans = 0;
    int second_fan_triangle = -1;
    for (std::size_t s = 0; s < j - i; ++s) {
      if (seen[s]) continue;
      ++fans;
      if (fans == 2) second_fan_triangle = corners[i + s].triangle;
      std::size_t cur = s;
      while (!seen[cur]) {
        seen[cur] = 1;
        const int next = corners[i + cur].to;
        const auto it = std::lower_bound(corners.begin() + static_cast<std::ptrdiff_t>(i),
                                         corners.begin() + static_cast<std::ptrdiff_t>(j), next,
                                         [](const Corner& c, int f) { return c.from < f; });
        if (it == corners.begin() + static_cast<std::ptrdiff_t>(j) || it->from != next) break;  // cannot happen
        cur = static_cast<std::size_t>(it - (corners.begin() + static_cast<std::ptrdiff_t>(i)));
      }
    }
    if (fans > 1)
      throw_mesh_defect(m.source, "non-manifold mesh: " + std::to_string(fans) +
                                      " separate fans of faces meet at vertex " + m.name.vertex(corners[i].v) + " (" +
                                      m.name.faces(m.origin[static_cast<std::size_t>(corners[i].triangle)],
                                                   m.origin[static_cast<std::size_t>(second_fan_triangle)]) +
                                      " touch only there)");
    i = j;
  }
}

// The connected components (through shared edges), numbered by their first
// triangle: each triangle's, each one's first triangle, vertices and signed volume.
struct Components {
  std::vector<int> component;
  std::vector<int> first_triangle;
  std::vector<std::vector<int>> vertices;
  std::vector<double> volume;

  [[nodiscard]] std::size_t count() const { return first_triangle.size(); }
  [[nodiscard]] std::string name(const MeshCheck& m, int c) const {
    return "the component containing " + m.tface(first_triangle[static_cast<std::size_t>(c)]);
  }
};

Components find_components(const MeshCheck& m, const std::vector<EdgeUse>& uses) {
  const auto& tri = m.tri;
  UnionFind components(tri.size());
  for (std::size_t i = 0; i + 1 < uses.size(); ++i)
    if (uses[i].a == uses[i + 1].a && uses[i].b == uses[i + 1].b)
      components.unite(uses[i].triangle, uses[i + 1].triangle);
  Components out;
  out.component.resize(tri.size());
  std::map<int, int> id;
  for (std::size_t t = 0; t < tri.size(); ++t) {
    const int root = components.find(static_cast<int>(t));
    auto [it, inserted] = id.emplace(root, static_cast<int>(out.first_triangle.size()));
    if (inserted) out.first_triangle.push_back(static_cast<int>(t));
    out.component[t] = it->second;
  }
  out.vertices.resize(out.count());
  std::vector<int> mark(m.vertices.size(), -1);
  for (std::size_t t = 0; t < tri.size(); ++t)
    for (const int v : tri[t])
      if (mark[static_cast<std::size_t>(v)] != out.component[t]) {
        mark[static_cast<std::size_t>(v)] = out.component[t];
        out.vertices[static_cast<std::size_t>(out.component[t])].push_back(v);
      }
  return out;
}

// Zero volume (exact: all vertices of a component in one plane), then each
// component's signed volume (its orientation).
void check_volumes(const MeshCheck& m, Components& k) {
  const auto& tri = m.tri;
  for (std::size_t c = 0; c < k.count(); ++c) {
    const auto& t0 = tri[static_cast<std::size_t>(k.first_triangle[c])];
    const Point3 p = m.point(t0[0]), q = m.point(t0[1]), r = m.point(t0[2]);
    bool flat = true;
    for (const int v : k.vertices[c])
      if (CGAL::orientation(p, q, r, m.point(v)) != CGAL::COPLANAR) {
        flat = false;
        break;
      }
    if (flat)
      throw_input_error(m.source, "zero volume: " + k.name(m, static_cast<int>(c)) +
                                      " is flat (all its vertices lie in one plane)");
  }
  k.volume.assign(k.count(), 0.0);
  const auto& vertices = m.vertices;
  for (std::size_t t = 0; t < tri.size(); ++t) {
    const auto c = static_cast<std::size_t>(k.component[t]);
    const Vec3& o = vertices[static_cast<std::size_t>(tri[static_cast<std::size_t>(k.first_triangle[c])][0])];
    const Vec3 a = vertices[static_cast<std::size_t>(tri[t][0])] - o;
    const Vec3 b = vertices[static_cast<std::size_t>(tri[t][1])] - o;
    const Vec3 d = vertices[static_cast<std::size_t>(tri[t][2])] - o;
    k.volume[c] += a.dot(b.cross(d)) / 6.0;
  }
}

// The vertices the remaining faces use, in order of first use, and each
// input vertex's index among them (-1: unused).
struct CompactVertices {
  std::vector<int> index;
  std::vector<Vec3> vertices;
};

CompactVertices compact_vertices(const MeshCheck& m) {
  CompactVertices out;
  out.index.assign(m.vertices.size(), -1);
  for (const auto& t : m.tri)
    for (const int v : t)
      if (out.index[static_cast<std::size_t>(v)] < 0) {
        out.index[static_cast<std::size_t>(v)] = static_cast<int>(out.vertices.size());
        out.vertices.push_back(m.vertices[static_cast<std::size_t>(v)]);
      }
  return out;
}

// Self-intersection (CGAL, exact predicates), on a compact half-edge mesh.
void check_self_intersection(const MeshCheck& m, const CompactVertices& compact) {
  const auto& tri = m.tri;
  SurfaceMesh sm;
  sm.reserve(static_cast<SurfaceMesh::size_type>(compact.vertices.size()),
             static_cast<SurfaceMesh::size_type>(3 * tri.size() / 2), static_cast<SurfaceMesh::size_type>(tri.size()));
  std::vector<SurfaceMesh::Vertex_index> handles;
  handles.reserve(compact.vertices.size());
  for (const auto& p : compact.vertices) handles.push_back(sm.add_vertex(Point3(p.x(), p.y(), p.z())));
  auto handle = [&](int v) { return handles[static_cast<std::size_t>(compact.index[static_cast<std::size_t>(v)])]; };
  for (std::size_t t = 0; t < tri.size(); ++t) {
    const auto f = sm.add_face(handle(tri[t][0]), handle(tri[t][1]), handle(tri[t][2]));
    if (f == SurfaceMesh::null_face())
      throw_mesh_defect(m.source,
                        "non-manifold mesh: " + m.tface(static_cast<int>(t)) + " cannot be joined to its neighbours");
  }
  std::vector<std::pair<SurfaceMesh::Face_index, SurfaceMesh::Face_index>> pairs;
  CGAL::Polygon_mesh_processing::self_intersections(sm, std::back_inserter(pairs), CGAL::parameters::maximum_number(1));
  if (pairs.empty()) return;
  auto ta = static_cast<std::size_t>(static_cast<SurfaceMesh::size_type>(pairs.front().first));
  auto tb = static_cast<std::size_t>(static_cast<SurfaceMesh::size_type>(pairs.front().second));
  const auto& name = m.name;
  if (name.face_number(m.origin[ta]) > name.face_number(m.origin[tb])) std::swap(ta, tb);
  if (name.face_number(m.origin[ta]) == name.face_number(m.origin[tb]))
    throw_mesh_defect(m.source, "self-intersecting mesh: " + m.tface(static_cast<int>(ta)) +
                                    " overlaps itself (a polygon face that is not simple, or too far from planar "
                                    "for its triangles not to cross)");
  throw_mesh_defect(m.source, "self-intersecting mesh: " + name.faces(m.origin[ta], m.origin[tb]) + " intersect (" +
                                  m.tface(static_cast<int>(ta)) + ", " + m.tface(static_cast<int>(tb)) + ")");
}

// Nesting: a component inside another one that faces the other way (its
// signed volume has the other sign: its faces look into the space it bounds)
// is an enclosed void of that one. Returns, per component, the component it
// is a void of (-1: none). Any other nesting (a shell inside another facing
// the same way, a component inside a void) is refused.
std::vector<int> find_voids(const MeshCheck& m, const Components& k) {
  const std::size_t ncomp = k.count();
  std::vector<int> void_of(ncomp, -1);
  if (ncomp <= 1) return void_of;
  const auto& tri = m.tri;
  std::vector<CGAL::Bbox_3> box(ncomp);
  for (std::size_t c = 0; c < ncomp; ++c)
    for (const int v : k.vertices[c]) box[c] += m.point(v).bbox();
  using CBox = CGAL::Box_intersection_d::Box_with_info_d<double, 3, std::size_t>;
  std::vector<CBox> cboxes;
  for (std::size_t c = 0; c < ncomp; ++c) cboxes.emplace_back(box[c], c);
  std::vector<std::pair<std::size_t, std::size_t>> candidates;  // (inner, outer)
  auto inside_box = [&](std::size_t i, std::size_t o) {
    return box[o].xmin() <= box[i].xmin() && box[o].ymin() <= box[i].ymin() && box[o].zmin() <= box[i].zmin() &&
           box[i].xmax() <= box[o].xmax() && box[i].ymax() <= box[o].ymax() && box[i].zmax() <= box[o].zmax();
  };
  CGAL::box_self_intersection_d(cboxes.begin(), cboxes.end(), [&](const CBox& x, const CBox& y) {
    if (inside_box(x.info(), y.info())) candidates.emplace_back(x.info(), y.info());
    if (inside_box(y.info(), x.info())) candidates.emplace_back(y.info(), x.info());
  });
  std::sort(candidates.begin(), candidates.end());
  std::map<std::size_t,
           std::pair<std::unique_ptr<SurfaceMesh>, std::unique_ptr<CGAL::Side_of_triangle_mesh<SurfaceMesh, K>>>>
      testers;
  std::vector<std::vector<std::size_t>> around(ncomp);  // the components each one lies inside
  for (const auto& [inner, outer] : candidates) {
    auto it = testers.find(outer);
    if (it == testers.end()) {
      auto sm = std::make_unique<SurfaceMesh>();
      std::map<int, SurfaceMesh::Vertex_index> local;
      for (const int v : k.vertices[outer]) local.emplace(v, sm->add_vertex(m.point(v)));
      for (std::size_t t = 0; t < tri.size(); ++t)
        if (static_cast<std::size_t>(k.component[t]) == outer)
          sm->add_face(local.at(tri[t][0]), local.at(tri[t][1]), local.at(tri[t][2]));
      auto side = std::make_unique<CGAL::Side_of_triangle_mesh<SurfaceMesh, K>>(*sm);
      it = testers.emplace(outer, std::make_pair(std::move(sm), std::move(side))).first;
    }
    // The surfaces do not meet (checked before): one vertex decides.
    if ((*it->second.second)(m.point(k.vertices[inner].front())) == CGAL::ON_BOUNDED_SIDE)
      around[inner].push_back(outer);
  }
  for (std::size_t inner = 0; inner < ncomp; ++inner) {
    if (around[inner].empty()) continue;
    const std::size_t outer = around[inner].front();
    const auto name = [&](std::size_t c) { return k.name(m, static_cast<int>(c)); };
    if (around[inner].size() > 1)
      throw_input_error(m.source, name(inner) + " is inside " + name(outer) + " and " + name(around[inner][1]) +
                                      " (a solid inside an enclosed void is not supported by this version)");
    if ((k.volume[inner] < 0) == (k.volume[outer] < 0))
      throw_input_error(m.source, name(inner) + " is inside " + name(outer) +
                                      " (nested components enclose an inaccessible hole; an enclosed void's surface "
                                      "must face into the void, the other way from the surface around it)");
    void_of[inner] = static_cast<int>(outer);
  }
  return void_of;
}

// The triangles of the components `keep` selects, on their own compact
// vertices, each component oriented outward from the region it bounds.
TriangleMesh mesh_of_components(const MeshCheck& m, const Components& k, const std::function<bool(int)>& keep) {
  TriangleMesh out;
  std::vector<int> index(m.vertices.size(), -1);
  for (std::size_t t = 0; t < m.tri.size(); ++t) {
    const int c = k.component[t];
    if (!keep(c)) continue;
    std::array<int, 3> r{};
    for (int i = 0; i < 3; ++i) {
      int& at = index[static_cast<std::size_t>(m.tri[t][static_cast<std::size_t>(i)])];
      if (at < 0) {
        at = static_cast<int>(out.vertices.size());
        out.vertices.push_back(m.vertices[static_cast<std::size_t>(m.tri[t][static_cast<std::size_t>(i)])]);
      }
      r[static_cast<std::size_t>(i)] = at;
    }
    if (k.volume[static_cast<std::size_t>(c)] < 0) std::swap(r[1], r[2]);
    out.triangles.push_back(r);
  }
  return out;
}

// The notes on the repairs made.
void add_repair_notes(Object& object, const MeshCheck& m, const MergedVertices& merged,
                      const std::vector<std::size_t>& degenerate, const Components& k,
                      const std::vector<int>& void_of) {
  std::size_t flipped = 0, voids = 0;
  for (std::size_t c = 0; c < k.count(); ++c) {
    if (void_of[c] >= 0) {
      ++voids;  // faces into the void: facing the other way is what makes it one
    } else if (k.volume[c] < 0) {
      ++flipped;
    }
  }
  if (!m.info.vertices_by_position && merged.exact_merged > 0)
    object.notes.push_back("merged " + plural(merged.exact_merged, "duplicate vertex", "duplicate vertices") +
                           " (same position as another vertex)");
  if (merged.near_merged > 0)
    object.notes.push_back("merged " + plural(merged.near_merged, "near-duplicate vertex", "near-duplicate vertices") +
                           " (closer than 1e-12 times the bounding-box diagonal, " + round_trip_number(merged.tol) + ")");
  if (merged.unreferenced > 0)
    object.notes.push_back("ignored " + plural(merged.unreferenced, "unreferenced vertex", "unreferenced vertices"));
  if (!degenerate.empty())
    object.notes.push_back("removed " +
                           plural(degenerate.size(), "degenerate (zero-area) face", "degenerate (zero-area) faces") +
                           " (the first " + m.name.face(degenerate.front()) + "); the mesh stays closed");
  if (voids > 0) {
    std::string which;
    for (std::size_t c = 0; c < k.count(); ++c)
      if (void_of[c] >= 0)
        which += (which.empty() ? "" : "; ") + k.name(m, static_cast<int>(c)) + " inside " + k.name(m, void_of[c]);
    object.notes.push_back(plural(voids, "enclosed void", "enclosed voids") + " (" + which +
                           "): free space the object encloses; a finger in it cages the object at every dispersion");
  }
  if (flipped > 0) {
    if (k.count() - voids == 1)
      object.notes.push_back("the mesh was inside out (negative signed volume); flipped its orientation to outward");
    else
      object.notes.push_back("flipped the orientation of " + std::to_string(flipped) + " of " +
                             std::to_string(k.count()) + " components (negative signed volume) to outward");
  }
}

}  // namespace

void validate_mesh(Object& object) { validate_mesh(object, MeshSourceInfo{}); }

void validate_mesh(Object& object, const MeshSourceInfo& info) {
  if (object.dimension != 3) throw_input_error(object.source, "expected a 3D object");
  const auto& input = object.mesh.triangles;
  const Namer name(object, info);
  MeshCheck m{object.source, object.mesh.vertices, info, name, {}, {}, {}};
  check_counts_and_values(m, input);
  const MergedVertices merged = merge_vertices(m, input);
  const std::vector<std::size_t> degenerate = drop_degenerate_faces(m, input, merged.rep);
  check_duplicate_faces(m);
  const std::vector<EdgeUse> uses = check_edges(m);
  check_vertex_fans(m);
  Components components = find_components(m, uses);
  check_volumes(m, components);
  {
    const ProgressStage progress("checking " + std::to_string(m.tri.size()) + " triangles for self-intersections");
    check_self_intersection(m, compact_vertices(m));
  }
  const std::vector<int> void_of = find_voids(m, components);

  // Output: each component on compact vertices, outward from the region it
  // bounds; voids apart, so that `mesh` is the object with its voids filled.
  add_repair_notes(object, m, merged, degenerate, components, void_of);
  std::vector<TriangleMesh> voids;
  for (std::size_t c = 0; c < components.count(); ++c)
    if (void_of[c] >= 0)
      voids.push_back(mesh_of_components(m, components, [&](int d) { return d == static_cast<int>(c); }));
  // Vertices in order of first use, as compact_vertices numbers them.
  object.mesh = mesh_of_components(m, components, [&](int c) { return void_of[static_cast<std::size_t>(c)] < 0; });
  object.voids = std::move(voids);
}

}  // namespace caging

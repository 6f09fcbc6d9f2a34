#include "caging/validation/geometry.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#define TETLIBRARY
#include <tetgen.h>

#include "caging/geometry/holes.h"
#include "caging/support/run_in_child.h"

namespace caging::validation {
namespace {

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

double polygon_scale(const std::vector<Vec2>& poly) {
  double s = 0.0;
  for (const auto& p : poly) s = std::max(s, p.cwiseAbs().maxCoeff());
  return std::max(s, 1e-300);
}

// Strictly inside or on the boundary of triangle abc (CCW), with tolerance eps.
bool in_triangle(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c, double eps) {
  return cross2(b - a, p - a) >= -eps && cross2(c - b, p - b) >= -eps && cross2(a - c, p - c) >= -eps;
}

bool is_convex_ccw(const std::vector<Vec2>& poly, const std::vector<int>& idx, double eps) {
  const std::size_t n = idx.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = poly[idx[(i + n - 1) % n]];
    const Vec2& b = poly[idx[i]];
    const Vec2& c = poly[idx[(i + 1) % n]];
    if (cross2(b - a, c - b) < -eps) return false;
  }
  return true;
}

double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// Closest distance from p to triangle abc (Ericson, Real-Time Collision Detection 5.1.5).
double distance_to_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.norm();
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

// Solid angle of triangle abc seen from p (van Oosterom-Strackee), for the winding number.
double solid_angle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 x = a - p, y = b - p, z = c - p;
  const double lx = x.norm(), ly = y.norm(), lz = z.norm();
  const double num = x.dot(y.cross(z));
  const double den = lx * ly * lz + x.dot(y) * lz + y.dot(z) * lx + z.dot(x) * ly;
  return 2.0 * std::atan2(num, den);
}

struct Plane {
  Vec3 n;  // unit outward normal
  double d;  // n.x <= d inside
};

struct Piece3 {
  std::vector<int> verts;  // indices into the point list
  std::vector<Plane> planes;
  bool alive = true;
};

// Every ring of a 2D object: outlines and islands counter-clockwise, holes clockwise.
std::vector<const std::vector<Vec2>*> rings_of(const Object& object) {
  std::vector<const std::vector<Vec2>*> rings;
  for (const auto& p : object.polygons) rings.push_back(&p);
  for (const auto& r : object.nested) rings.push_back(&r.points);
  return rings;
}

bool coplanar(const Plane& a, const Plane& b, double eps) {
  return a.n.dot(b.n) > 1.0 - 1e-9 && std::abs(a.d - b.d) <= eps;
}

}  // namespace

std::vector<std::array<int, 3>> ear_clip(const std::vector<Vec2>& polygon) {
  const int n = static_cast<int>(polygon.size());
  if (n < 3) throw std::invalid_argument("ear_clip: fewer than 3 vertices");
  const double eps = 1e-14 * polygon_scale(polygon) * polygon_scale(polygon);
  std::vector<int> ring(n);
  std::iota(ring.begin(), ring.end(), 0);
  std::vector<std::array<int, 3>> out;
  while (ring.size() > 3) {
    const std::size_t m = ring.size();
    bool clipped = false;
    for (std::size_t i = 0; i < m && !clipped; ++i) {
      const int ia = ring[(i + m - 1) % m], ib = ring[i], ic = ring[(i + 1) % m];
      const Vec2 &a = polygon[ia], &b = polygon[ib], &c = polygon[ic];
      if (cross2(b - a, c - b) <= eps) continue;  // reflex or flat
      bool empty = true;
      for (std::size_t j = 0; j < m && empty; ++j) {
        const int k = ring[j];
        if (k == ia || k == ib || k == ic) continue;
        // Vertices coinciding with a, b or c (none in a validated polygon) would block too.
        if (in_triangle(polygon[k], a, b, c, eps)) empty = false;
      }
      if (!empty) continue;
      out.push_back({ia, ib, ic});
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
    }
    if (!clipped) {
      // Only flat (collinear) vertices can block a simple polygon: drop one.
      bool dropped = false;
      for (std::size_t i = 0; i < m && !dropped; ++i) {
        const Vec2 &a = polygon[ring[(i + m - 1) % m]], &b = polygon[ring[i]], &c = polygon[ring[(i + 1) % m]];
        if (std::abs(cross2(b - a, c - b)) <= eps) {
          ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i));
          dropped = true;
        }
      }
      if (!dropped) throw std::invalid_argument("ear_clip: polygon is not simple and counter-clockwise");
    }
  }
  if (cross2(polygon[ring[1]] - polygon[ring[0]], polygon[ring[2]] - polygon[ring[1]]) > eps)
    out.push_back({ring[0], ring[1], ring[2]});
  return out;
}

std::vector<std::vector<int>> merge_convex(const std::vector<Vec2>& polygon,
                                          const std::vector<std::array<int, 3>>& triangles) {
  const double eps = 1e-14 * polygon_scale(polygon) * polygon_scale(polygon);
  std::vector<std::vector<int>> pieces;
  for (const auto& t : triangles) pieces.push_back({t[0], t[1], t[2]});
  // Hertel-Mehlhorn: merge two pieces across a shared diagonal while convex.
  bool merged = true;
  while (merged) {
    merged = false;
    for (std::size_t p = 0; p < pieces.size() && !merged; ++p) {
      for (std::size_t q = p + 1; q < pieces.size() && !merged; ++q) {
        const auto& A = pieces[p];
        const auto& B = pieces[q];
        for (std::size_t i = 0; i < A.size() && !merged; ++i) {
          const int u = A[i], v = A[(i + 1) % A.size()];
          // B must contain the edge v -> u.
          for (std::size_t j = 0; j < B.size(); ++j) {
            if (B[j] != v || B[(j + 1) % B.size()] != u) continue;
            std::vector<int> m;
            // A from v around to u, then B from u (exclusive) around to v (exclusive).
            for (std::size_t k = 0; k < A.size(); ++k) m.push_back(A[(i + 1 + k) % A.size()]);
            for (std::size_t k = 2; k < B.size(); ++k) m.push_back(B[(j + k) % B.size()]);
            if (is_convex_ccw(polygon, m, eps)) {
              pieces[p] = std::move(m);
              pieces.erase(pieces.begin() + static_cast<std::ptrdiff_t>(q));
              merged = true;
            }
            break;
          }
        }
      }
    }
  }
  return pieces;
}

std::vector<std::vector<int>> convex_partition(const std::vector<Vec2>& polygon) {
  return merge_convex(polygon, ear_clip(polygon));
}

std::vector<std::vector<Vec3>> convex_decomposition_3d(const TriangleMesh& mesh) {
  // The mesh is validated (closed, manifold, not self-intersecting), so -p
  // succeeds; TetGen 1.5's failure path is not safe to recover from (and its
  // assertions abort), so it runs in a child process.
  const std::string reply = run_in_child(
      [&] {
        tetgenio in, out;
        in.firstnumber = 0;
        in.numberofpoints = static_cast<int>(mesh.vertices.size());
        in.pointlist = new REAL[3 * mesh.vertices.size()];
        for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
          for (int k = 0; k < 3; ++k) in.pointlist[3 * i + k] = mesh.vertices[i][k];
        in.numberoffacets = static_cast<int>(mesh.triangles.size());
        in.facetlist = new tetgenio::facet[mesh.triangles.size()];
        for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
          tetgenio::facet& facet = in.facetlist[f];
          facet.numberofpolygons = 1;
          facet.polygonlist = new tetgenio::polygon[1];
          facet.numberofholes = 0;
          facet.holelist = nullptr;
          facet.polygonlist[0].numberofvertices = 3;
          facet.polygonlist[0].vertexlist = new int[3];
          for (int k = 0; k < 3; ++k) facet.polygonlist[0].vertexlist[k] = mesh.triangles[f][k];
        }
        static_assert(sizeof(REAL) == sizeof(double));
        char switches[] = "pQ";
        tetrahedralize(switches, &in, &out);
        if (out.numberoftetrahedra <= 0) throw std::runtime_error("TetGen produced no tetrahedra");
        const int counts[2] = {out.numberofpoints, out.numberoftetrahedra};
        std::string bytes(reinterpret_cast<const char*>(counts), sizeof counts);
        bytes.append(reinterpret_cast<const char*>(out.pointlist), sizeof(REAL) * 3 * out.numberofpoints);
        bytes.append(reinterpret_cast<const char*>(out.tetrahedronlist), sizeof(int) * 4 * out.numberoftetrahedra);
        return bytes;
      },
      "convex decomposition: TetGen");
  int counts[2];
  if (reply.size() < sizeof counts) throw std::runtime_error("convex decomposition: truncated TetGen reply");
  std::memcpy(counts, reply.data(), sizeof counts);
  const std::size_t point_bytes = sizeof(double) * 3 * static_cast<std::size_t>(counts[0]);
  const std::size_t tet_bytes = sizeof(int) * 4 * static_cast<std::size_t>(counts[1]);
  if (reply.size() != sizeof counts + point_bytes + tet_bytes)
    throw std::runtime_error("convex decomposition: truncated TetGen reply");
  std::vector<Vec3> pts(static_cast<std::size_t>(counts[0]));
  for (std::size_t i = 0; i < pts.size(); ++i)
    std::memcpy(pts[i].data(), reply.data() + sizeof counts + sizeof(double) * 3 * i, sizeof(double) * 3);
  std::vector<int> tetrahedra(4 * static_cast<std::size_t>(counts[1]));
  std::memcpy(tetrahedra.data(), reply.data() + sizeof counts + point_bytes, tet_bytes);
  double scale = 0.0;
  for (const auto& p : pts) scale = std::max(scale, p.cwiseAbs().maxCoeff());
  const double eps = 1e-9 * std::max(scale, 1e-300);

  std::vector<Piece3> pieces;
  std::map<std::array<int, 3>, std::vector<int>> face_owner;  // sorted face -> tets
  std::vector<int> owner;                                     // tet -> piece (union-find root)
  for (int t = 0; t < counts[1]; ++t) {
    std::array<int, 4> v{};
    for (int k = 0; k < 4; ++k) v[static_cast<std::size_t>(k)] = tetrahedra[4 * static_cast<std::size_t>(t) + k];
    Piece3 piece;
    piece.verts.assign(v.begin(), v.end());
    const double vol = (pts[v[1]] - pts[v[0]]).cross(pts[v[2]] - pts[v[0]]).dot(pts[v[3]] - pts[v[0]]);
    if (std::abs(vol) <= eps * eps * eps) continue;  // flat sliver: contributes no volume
    for (int k = 0; k < 4; ++k) {
      std::array<int, 3> f{};
      int j = 0;
      for (int l = 0; l < 4; ++l)
        if (l != k) f[static_cast<std::size_t>(j++)] = v[static_cast<std::size_t>(l)];
      Vec3 n = (pts[f[1]] - pts[f[0]]).cross(pts[f[2]] - pts[f[0]]);
      n.normalize();
      double d = n.dot(pts[f[0]]);
      if (n.dot(pts[v[static_cast<std::size_t>(k)]]) > d) n = -n, d = -d;
      piece.planes.push_back({n, d});
      std::sort(f.begin(), f.end());
      face_owner[f].push_back(static_cast<int>(pieces.size()));
    }
    pieces.push_back(std::move(piece));
  }
  owner.resize(pieces.size());
  std::iota(owner.begin(), owner.end(), 0);
  auto find = [&](int x) {
    while (owner[static_cast<std::size_t>(x)] != x) x = owner[static_cast<std::size_t>(x)] = owner[static_cast<std::size_t>(owner[static_cast<std::size_t>(x)])];
    return x;
  };
  auto inside_all = [&](const Piece3& a, const Piece3& b, const Plane& shared) {
    for (const auto& pl : a.planes) {
      if (coplanar(pl, shared, eps) || coplanar(pl, Plane{-shared.n, -shared.d}, eps)) continue;
      for (int vi : b.verts)
        if (pl.n.dot(pts[static_cast<std::size_t>(vi)]) > pl.d + eps) return false;
    }
    return true;
  };
  // Greedy merging across shared triangles (see the proof in the note of
  // convex_decomposition_3d: the union of A and B, on opposite sides of a
  // common facet plane H, is convex iff each lies in the other's half-spaces
  // other than H).
  bool merged = true;
  while (merged) {
    merged = false;
    for (const auto& [face, tets] : face_owner) {
      if (tets.size() != 2) continue;
      const int a = find(tets[0]), b = find(tets[1]);
      if (a == b) continue;
      Piece3& A = pieces[static_cast<std::size_t>(a)];
      Piece3& B = pieces[static_cast<std::size_t>(b)];
      Vec3 n = (pts[face[1]] - pts[face[0]]).cross(pts[face[2]] - pts[face[0]]).normalized();
      const Plane shared{n, n.dot(pts[face[0]])};
      if (!inside_all(A, B, shared) || !inside_all(B, A, shared)) continue;
      std::vector<Plane> planes;
      auto add_planes = [&](const Piece3& p) {
        for (const auto& pl : p.planes) {
          if (coplanar(pl, shared, eps) || coplanar(pl, Plane{-shared.n, -shared.d}, eps)) continue;
          bool dup = false;
          for (const auto& q : planes) dup = dup || coplanar(pl, q, eps);
          if (!dup) planes.push_back(pl);
        }
      };
      add_planes(A);
      add_planes(B);
      A.planes = std::move(planes);
      for (int vi : B.verts)
        if (std::find(A.verts.begin(), A.verts.end(), vi) == A.verts.end()) A.verts.push_back(vi);
      B.alive = false;
      owner[static_cast<std::size_t>(b)] = a;
      merged = true;
    }
  }
  std::vector<std::vector<Vec3>> result;
  for (const auto& p : pieces) {
    if (!p.alive) continue;
    std::vector<Vec3> v;
    for (int vi : p.verts) v.push_back(pts[static_cast<std::size_t>(vi)]);
    result.push_back(std::move(v));
  }
  return result;
}

RigidBodyModel make_rigid_body(const Object& object, double thickness_fraction) {
  RigidBodyModel body;
  body.dimension = object.dimension;
  if (object.dimension == 2) {
    // Area moments of the polygons (CCW): area, first and second moments about the origin.
    double area = 0.0, sxx = 0.0, syy = 0.0;
    Vec2 first = Vec2::Zero();
    for (const auto* ring : rings_of(object)) {
      const auto& poly = *ring;
      for (std::size_t i = 0; i < poly.size(); ++i) {
        const Vec2& a = poly[i];
        const Vec2& b = poly[(i + 1) % poly.size()];
        const double cr = cross2(a, b);
        area += cr / 2;
        first += cr / 6 * (a + b);
        sxx += cr / 12 * (a.x() * a.x() + a.x() * b.x() + b.x() * b.x());
        syy += cr / 12 * (a.y() * a.y() + a.y() * b.y() + b.y() * b.y());
      }
    }
    if (!(area > 0)) throw std::invalid_argument("make_rigid_body: polygon area is not positive");
    const Vec2 c = first / area;
    const double jzz = sxx + syy - area * c.squaredNorm();  // polar moment about the centroid
    body.centroid = Vec3(c.x(), c.y(), 0.0);
    for (const auto& poly : object.polygons)
      for (const auto& p : poly) body.circumradius = std::max(body.circumradius, (p - c).norm());
    body.thickness = thickness_fraction * body.circumradius;
    body.volume = area * body.thickness;
    body.mass = body.volume;
    // The planar joint uses only Izz (and the mass); the out-of-plane entries
    // are set equal to it so both engines see the same isotropic tensor.
    const double izz = jzz * body.thickness;
    body.inertia = Eigen::Matrix3d::Identity() * izz;
    const double h = body.thickness / 2;
    auto add_pieces = [&](const std::vector<Vec2>& points, const std::vector<std::vector<int>>& partition) {
      for (const auto& idx : partition) {
        ConvexPiece piece;
        for (int z = -1; z <= 1; z += 2)
          for (int i : idx) piece.vertices.emplace_back(points[i].x() - c.x(), points[i].y() - c.y(), z * h);
        body.pieces.push_back(std::move(piece));
      }
    };
    if (object.nested.empty()) {
      for (const auto& poly : object.polygons) add_pieces(poly, convex_partition(poly));
    } else {
      // Holes: the solid triangulated around them (ear clipping takes simple polygons only).
      const SolidTriangulation solid = solid_triangulation(object);
      add_pieces(solid.vertices, merge_convex(solid.vertices, solid.triangles));
    }
    return body;
  }
  // 3D: signed tetrahedra from the origin to each outward triangle.
  const auto& V = object.mesh.vertices;
  double vol = 0.0;
  Vec3 first = Vec3::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // integral of x x^T
  for (const auto& t : object.mesh.triangles) {
    const Vec3 &a = V[t[0]], &b = V[t[1]], &c = V[t[2]];
    const double v = a.dot(b.cross(c)) / 6.0;
    vol += v;
    first += v * (a + b + c) / 4.0;
    const Vec3 s = a + b + c;
    second += v / 20.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  if (!(vol > 0)) throw std::invalid_argument("make_rigid_body: mesh volume is not positive");
  const Vec3 c = first / vol;
  const Eigen::Matrix3d sc = second - vol * c * c.transpose();
  body.centroid = c;
  body.volume = vol;
  body.mass = vol;
  body.inertia = sc.trace() * Eigen::Matrix3d::Identity() - sc;
  for (const auto& p : V) body.circumradius = std::max(body.circumradius, (p - c).norm());
  for (auto& piece_pts : convex_decomposition_3d(object.mesh)) {
    ConvexPiece piece;
    for (const auto& p : piece_pts) piece.vertices.push_back(p - c);
    body.pieces.push_back(std::move(piece));
  }
  return body;
}

Vec3 signed_distance_gradient(const Object& object, const Vec3& p, double h) {
  Vec3 n = Vec3::Zero();
  for (int k = 0; k < object.dimension; ++k) {
    Vec3 e = Vec3::Zero();
    e[k] = h;
    n[k] = signed_distance(object, p + e) - signed_distance(object, p - e);
  }
  return n;
}

double signed_distance(const Object& object, const Vec3& p) {
  if (object.dimension == 2) {
    const Vec2 q(p.x(), p.y());
    double dist = std::numeric_limits<double>::infinity();
    int winding = 0;  // holes are clockwise: inside one the windings cancel
    for (const auto* ring : rings_of(object)) {
      const auto& poly = *ring;
      for (std::size_t i = 0; i < poly.size(); ++i) {
        const Vec2& a = poly[i];
        const Vec2& b = poly[(i + 1) % poly.size()];
        dist = std::min(dist, distance_to_segment(q, a, b));
        if (a.y() <= q.y()) {
          if (b.y() > q.y() && cross2(b - a, q - a) > 0) ++winding;
        } else if (b.y() <= q.y() && cross2(b - a, q - a) < 0) {
          --winding;
        }
      }
    }
    return winding != 0 ? -dist : dist;
  }
  const auto& V = object.mesh.vertices;
  double dist = std::numeric_limits<double>::infinity();
  double omega = 0.0;
  for (const auto& t : object.mesh.triangles) {
    dist = std::min(dist, distance_to_triangle(p, V[t[0]], V[t[1]], V[t[2]]));
    omega += solid_angle(p, V[t[0]], V[t[1]], V[t[2]]);
  }
  const bool inside = std::abs(omega) > 2.0 * M_PI;  // winding number 1 inside, 0 outside
  return inside ? -dist : dist;
}

namespace {

// Distance along the ray p + t u to the first point with signed distance >= c,
// marching so that the segment stays outside the object (a step never exceeds
// the current signed distance, which is 1-Lipschitz, except for a floor of
// 1e-3 c when starting on the boundary). Infinity if the ray enters the object
// or does not reach the clearance within max_length.
double ray_to_clearance(const Object& object, const Vec3& p, const Vec3& u, double c, double inside_tolerance,
                        double max_length) {
  double t = 0.0;
  for (int guard = 0; guard < 4000 && t <= max_length; ++guard) {
    const double d = signed_distance(object, p + t * u);
    if (d >= c) return t;
    if (d < -inside_tolerance) return std::numeric_limits<double>::infinity();
    t += std::max(std::min(c - d, std::max(d, 0.0)), 1e-3 * c);
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace

Vec3 push_out(const Object& object, const Vec3& p0, double clearance, double inside_tolerance) {
  Vec3 p = p0;
  if (object.dimension == 2) p.z() = 0.0;
  const double d0 = signed_distance(object, p);
  if (d0 < -inside_tolerance)
    throw std::invalid_argument("finger point is inside the object (depth " + std::to_string(-d0) + ")");
  const int dims = object.dimension;
  // Fast path: gradient steps (enough on a face, an edge or a convex corner).
  for (int iter = 0; iter < 200; ++iter) {
    const double d = signed_distance(object, p);
    if (d >= clearance) return p;
    const double h = 1e-4 * clearance;
    Vec3 g = Vec3::Zero();
    for (int k = 0; k < dims; ++k) {
      Vec3 e = Vec3::Zero();
      e[k] = h;
      g[k] = (signed_distance(object, p + e) - signed_distance(object, p - e)) / (2 * h);
    }
    if (!(g.norm() > 1e-12)) break;
    p += (clearance - d + 1e-3 * clearance) * g.normalized();
  }
  // In a narrow notch (the saw's 11-degree teeth gaps) the gradient flips
  // between the two walls and the steps zig-zag: search straight rays instead
  // and take the shortest free one (720 directions in 2D, 2000 in 3D). The
  // point reached along a free straight ray is in the same free-space
  // component as the start.
  p = p0;
  if (dims == 2) p.z() = 0.0;
  const double max_length = 100.0 * clearance;
  double best = std::numeric_limits<double>::infinity();
  Vec3 best_u = Vec3::UnitX();
  const int n = dims == 2 ? 720 : 2000;
  for (int i = 0; i < n; ++i) {
    Vec3 u;
    if (dims == 2) {
      const double a = 2.0 * M_PI * i / n;
      u = Vec3(std::cos(a), std::sin(a), 0.0);
    } else {  // Fibonacci sphere
      const double z = 1.0 - (2.0 * i + 1.0) / n;
      const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
      const double a = M_PI * (3.0 - std::sqrt(5.0)) * i;
      u = Vec3(rho * std::cos(a), rho * std::sin(a), z);
    }
    const double t = ray_to_clearance(object, p, u, clearance, inside_tolerance, std::min(best, max_length));
    if (t < best) best = t, best_u = u;
  }
  if (!std::isfinite(best))
    throw NoRoomToPushOut("push_out: no free straight ray reaches the clearance " + std::to_string(clearance) +
                                " within " + std::to_string(max_length));
  return p + best * best_u;
}

}  // namespace caging::validation

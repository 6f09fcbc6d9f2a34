// 3D free-space decomposition: TetGen tetrahedralization of the box minus the
// (normalized) mesh, outside tetrahedra kept by the generalized winding number.
#define TETLIBRARY
#include <tetgen.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <ctime>
#include <limits>
#include <map>
#include <set>
#include <memory>
#include <new>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "caging/support/cancellation.h"
#include "caging/support/progress.h"
#include "caging/decomposition/decomposition.h"
#include "caging/support/run_in_child.h"
#include "support/raw_bytes.h"

namespace caging {
namespace {

std::string tetgen_error(int code) {
  switch (code) {
    case 1: return "out of memory";
    case 2: return "internal error";
    case 3: return "the mesh intersects itself";
    case 4: return "a very small input feature (nearly coincident vertices or edges)";
    case 5: return "two nearly coincident input facets";
    case 10: return "invalid input";
    default: return "error code " + std::to_string(code);
  }
}

// Generalized winding number of p with respect to a closed outward mesh
// (van Oosterom-Strackee solid angles): 1 inside, 0 outside.
double winding_number(const TriangleMesh& mesh, const Vec3& p) {
  double total = 0.0;
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.vertices[t[0]] - p;
    const Vec3 b = mesh.vertices[t[1]] - p;
    const Vec3 c = mesh.vertices[t[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double det = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    total += 2.0 * std::atan2(det, den);
  }
  return total / (4.0 * std::numbers::pi);
}

// TetGen 1.5.0's library entry point tetrahedralize() crashes on failure:
// terminatetetgen() frees the mesh pools and throws, then the unwinding
// destroys the tetgenmesh, which frees them again. So we drive the same steps
// (those of tetrahedralize() for -p[Y] without refinement) on a mesh we own,
// and after a failure clear its pointers before it is destroyed.
void run_tetgen_steps(tetgenbehavior& b, tetgenmesh& m, tetgenio& in, tetgenio& out) {
  m.b = &b;
  m.in = &in;
  m.addin = nullptr;
  m.initializepools();
  m.transfernodes();
  exactinit(b.verbose, b.noexact, b.nostaticfilter, m.xmax - m.xmin, m.ymax - m.ymin, m.zmax - m.zmin);
  clock_t ts = 0;
  m.incrementaldelaunay(ts);
  m.meshsurface();
  if (b.nobisect) {
    m.recoverboundary(ts);
  } else {
    m.constraineddelaunay(ts);
  }
  m.carveholes();
  if (b.nobisect && m.subvertstack->objects > 0l) m.suppresssteinerpoints();
  if (b.nobisect) m.recoverdelaunay();
  if (!b.nojettison && (m.dupverts > 0 || m.unuverts > 0)) m.jettisonnodes();
  out.firstnumber = in.firstnumber;
  out.mesh_dim = in.mesh_dim;
  m.outnodes(&out);
  if (m.tetrahedrons->items > 0l) m.outelements(&out);
}

// After terminatetetgen() the pools are freed (or, for failures it reports
// without a mesh, leaked): null every pointer ~tetgenmesh() would delete.
void forget_tetgen_memory(tetgenmesh& m) {
  m.bgm = nullptr;
  m.points = nullptr;
  m.dummypoint = nullptr;
  m.tetrahedrons = nullptr;
  m.subfaces = nullptr;
  m.subsegs = nullptr;
  m.tet2segpool = nullptr;
  m.tet2subpool = nullptr;
  m.flippool = nullptr;
  m.unflipqueue = nullptr;
  m.cavetetlist = m.cavebdrylist = m.caveoldtetlist = m.cavetetvertlist = nullptr;
  m.caveshlist = m.caveshbdlist = m.cavesegshlist = m.cavetetshlist = m.cavetetseglist = m.caveencshlist =
      m.caveencseglist = nullptr;
  m.subsegstack = m.subfacstack = m.subvertstack = nullptr;
  m.idx2facetlist = nullptr;
  m.facetverticeslist = nullptr;
  m.segmentendpointslist = nullptr;
  m.highordertable = nullptr;
}

struct TetgenResult {
  std::vector<Vec3> points;
  std::vector<std::array<int, 4>> tets;
};

TetgenResult run_tetgen_here(const TriangleMesh& mesh, double h, const char* switches_in) {
  tetgenio in;
  tetgenio out;
  in.firstnumber = 0;
  const int nm = static_cast<int>(mesh.vertices.size());
  in.numberofpoints = 8 + nm;
  in.pointlist = new REAL[3 * in.numberofpoints];
  for (int i = 0; i < 8; ++i) {
    in.pointlist[3 * i + 0] = (i & 1) ? h : -h;
    in.pointlist[3 * i + 1] = (i & 2) ? h : -h;
    in.pointlist[3 * i + 2] = (i & 4) ? h : -h;
  }
  for (int i = 0; i < nm; ++i)
    for (int k = 0; k < 3; ++k) in.pointlist[3 * (8 + i) + k] = mesh.vertices[i][k];

  static constexpr int kBoxFaces[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1},
                                          {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
  const int nt = static_cast<int>(mesh.triangles.size());
  in.numberoffacets = 6 + nt;
  in.facetlist = new tetgenio::facet[in.numberoffacets];
  in.facetmarkerlist = new int[in.numberoffacets];
  for (int f = 0; f < in.numberoffacets; ++f) {
    tetgenio::facet& facet = in.facetlist[f];
    tetgenio::init(&facet);
    facet.numberofpolygons = 1;
    facet.polygonlist = new tetgenio::polygon[1];
    tetgenio::polygon& poly = facet.polygonlist[0];
    tetgenio::init(&poly);
    if (f < 6) {
      poly.numberofvertices = 4;
      poly.vertexlist = new int[4];
      for (int k = 0; k < 4; ++k) poly.vertexlist[k] = kBoxFaces[f][k];
      in.facetmarkerlist[f] = 1;
    } else {
      poly.numberofvertices = 3;
      poly.vertexlist = new int[3];
      for (int k = 0; k < 3; ++k) poly.vertexlist[k] = 8 + mesh.triangles[f - 6][k];
      in.facetmarkerlist[f] = 2;
    }
  }

  tetgenbehavior behavior;
  std::string switches(switches_in);
  std::vector<char> buffer(switches.begin(), switches.end());
  buffer.push_back('\0');
  if (!behavior.parse_commandline(buffer.data()))
    throw std::runtime_error("decompose_3d: TetGen rejected the switches " + switches);
  auto mesher = std::make_unique<tetgenmesh>();
  try {
    run_tetgen_steps(behavior, *mesher, in, out);
  } catch (int code) {
    forget_tetgen_memory(*mesher);
    throw std::runtime_error("decompose_3d: TetGen failed (" + tetgen_error(code) + ")");
  } catch (const std::bad_alloc&) {
    forget_tetgen_memory(*mesher);
    throw std::runtime_error("decompose_3d: TetGen ran out of memory");
  }
  if (out.numberoftetrahedra <= 0 || out.numberofcorners < 4)
    throw std::runtime_error("decompose_3d: TetGen returned no tetrahedra");

  TetgenResult r;
  r.points.resize(out.numberofpoints);
  for (int i = 0; i < out.numberofpoints; ++i)
    r.points[i] = Vec3(out.pointlist[3 * i], out.pointlist[3 * i + 1], out.pointlist[3 * i + 2]);
  r.tets.resize(out.numberoftetrahedra);
  for (int t = 0; t < out.numberoftetrahedra; ++t)
    for (int k = 0; k < 4; ++k) r.tets[t][k] = out.tetrahedronlist[t * out.numberofcorners + k];
  return r;
}

using internal::put_raw;

template <class T>
void take(const std::string& in, std::size_t& at, T* data, std::size_t count) {
  internal::take_raw(in, at, data, count, "decompose_3d: TetGen");
}

// TetGen in a child process: its assertions abort and some failures corrupt
// its heap (see above), which must end the computation, not the program.
TetgenResult run_tetgen(const TriangleMesh& mesh, double h, const char* switches) {
  const std::string bytes = run_in_child(
      [&] {
        const TetgenResult r = run_tetgen_here(mesh, h, switches);
        std::string out;
        const std::size_t counts[2] = {r.points.size(), r.tets.size()};
        put_raw(out, counts, 2);
        for (const Vec3& p : r.points) put_raw(out, p.data(), 3);
        put_raw(out, r.tets.data(), r.tets.size());
        return out;
      },
      "decompose_3d: TetGen");
  TetgenResult r;
  std::size_t at = 0;
  std::size_t counts[2];
  take(bytes, at, counts, 2);
  if (bytes.size() != sizeof counts + counts[0] * 3 * sizeof(double) + counts[1] * sizeof(std::array<int, 4>))
    throw std::runtime_error("decompose_3d: truncated TetGen reply");
  r.points.resize(counts[0]);
  for (Vec3& p : r.points) take(bytes, at, p.data(), 3);
  r.tets.resize(counts[1]);
  take(bytes, at, r.tets.data(), r.tets.size());
  return r;
}

}  // namespace

namespace {

void check_mesh_in_box(const TriangleMesh& mesh, double h, const char* what) {
  if (mesh.vertices.size() < 4 || mesh.triangles.size() < 4)
    throw std::invalid_argument(std::string(what) + ": the mesh has too few vertices or triangles to be closed");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3& v = mesh.vertices[i];
    if (!v.allFinite() || v.cwiseAbs().maxCoeff() >= h)
      throw std::invalid_argument(std::string(what) + ": mesh vertex " + std::to_string(i) +
                                  " is not finite or not strictly inside the box");
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k : mesh.triangles[t])
      if (k < 0 || k >= static_cast<int>(mesh.vertices.size()))
        throw std::invalid_argument(std::string(what) + ": triangle " + std::to_string(t) +
                                    " has a vertex index out of range");
}

// Inside a closed mesh, by its bounding box and winding number. Centroids lie
// strictly inside a tetrahedron, never on a constrained surface, so the
// winding number is far from 1/2 (|w|: an inward mesh gives the same answer).
struct InsideTest {
  const TriangleMesh& mesh;
  Vec3 lo, hi;
  explicit InsideTest(const TriangleMesh& m) : mesh(m) {
    lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    hi = -lo;
    for (const auto& v : m.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  }
  [[nodiscard]] bool operator()(const Vec3& c) const {
    if ((c.array() < lo.array()).any() || (c.array() > hi.array()).any()) return false;
    return std::abs(winding_number(mesh, c)) >= 0.5;
  }
};

// Drops points no kept tetrahedron uses; the rest keep their order.
std::vector<Vec3> compact_points(const std::vector<Vec3>& all, std::vector<std::array<int, 4>>& tets) {
  std::vector<int> remap(all.size(), -1);
  for (const auto& t : tets)
    for (int k : t) remap[k] = 0;
  std::vector<Vec3> points;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (remap[i] < 0) continue;
    remap[i] = static_cast<int>(points.size());
    points.push_back(all[i]);
  }
  for (auto& t : tets)
    for (int& k : t) k = remap[k];
  return points;
}

}  // namespace

Decomposition<3> decompose_3d(const TriangleMesh& mesh, const DecompositionOptions& options) {
  const double h = options.box_half_width;
  if (!std::isfinite(h) || !(h > 0.0))
    throw std::invalid_argument("decompose_3d: box_half_width must be positive and finite");
  check_mesh_in_box(mesh, h, "decompose_3d");

  // Y: keep the input surfaces (box faces and mesh triangles) unsplit, so no
  // Steiner point lands on the box; Steiner points only in the interior.
  TetgenResult tg;
  {
    const ProgressStage progress("decomposition: tetrahedralizing (TetGen)");
    tg = run_tetgen(mesh, h, "pYzQ");
  }

  // Keep the tetrahedra outside the object.
  const InsideTest inside(mesh);
  std::vector<std::array<int, 4>> kept;
  kept.reserve(tg.tets.size());
  {
    ProgressStage labelling("decomposition: keeping the free tetrahedra");
    for (const auto& t : tg.tets) {
      labelling.step(&t - tg.tets.data(), static_cast<long long>(tg.tets.size()));
      const Vec3 c = 0.25 * (tg.points[t[0]] + tg.points[t[1]] + tg.points[t[2]] + tg.points[t[3]]);
      if (!inside(c)) kept.push_back(t);
    }
  }
  if (kept.empty()) throw std::runtime_error("decompose_3d: no free tetrahedra (is the mesh outward-oriented?)");

  // Points used only by object tetrahedra lie inside the object and go; the
  // rest keep their order: 8 box corners, the mesh vertices, Steiner points.
  std::vector<Vec3> points = compact_points(tg.points, kept);
  Decomposition<3> d;
  d.box_half_width = h;
  d.fine = simplicial_complex<3>(std::move(points), kept);
  finish_decomposition<3>(d, options.merge_cells);
  return d;
}

Decomposition<3> decompose_3d_bounded(const TriangleMesh& inner, const TriangleMesh& outer,
                                      const DecompositionOptions& options) {
  const double h = options.box_half_width;
  if (!std::isfinite(h) || !(h > 0.0))
    throw std::invalid_argument("decompose_3d_bounded: box_half_width must be positive and finite");
  check_mesh_in_box(inner, h, "decompose_3d_bounded (inner)");
  check_mesh_in_box(outer, h, "decompose_3d_bounded (outer)");
  // One piecewise linear complex with both surfaces: vertices with equal
  // coordinates shared, triangles both bounds have (same three vertices) once.
  // With inner == outer this is decompose_3d's input, in the same order.
  TriangleMesh plc;
  std::map<std::array<double, 3>, int> index_of;
  std::set<std::array<int, 3>> seen;
  auto add_mesh = [&](const TriangleMesh& m) {
    std::vector<int> id(m.vertices.size());
    for (std::size_t i = 0; i < m.vertices.size(); ++i) {
      const Vec3& p = m.vertices[i];
      const auto [it, fresh] = index_of.try_emplace({p.x(), p.y(), p.z()}, static_cast<int>(plc.vertices.size()));
      if (fresh) plc.vertices.push_back(p);
      id[i] = it->second;
    }
    for (const auto& t : m.triangles) {
      std::array<int, 3> r{id[t[0]], id[t[1]], id[t[2]]};
      std::array<int, 3> key = r;
      std::sort(key.begin(), key.end());
      if (seen.insert(key).second) plc.triangles.push_back(r);
    }
  };
  add_mesh(inner);
  add_mesh(outer);
  // TetGen 1.5.0 aborts (assertions, not error codes) on some nested inputs:
  // its point location on two concentric cubes with the default BRIO
  // insertion order (one Hilbert-sorted round, b/1, avoids it), and segment
  // recovery without Steiner points on the surfaces (Y) on grown meshes with
  // many nearly coplanar triangles. So Steiner points may split the two
  // surfaces here (the labels are by tetrahedron, unaffected). Equal bounds
  // keep decompose_3d's switches, so the results agree with it.
  const bool equal = plc.vertices.size() == inner.vertices.size() && plc.triangles.size() == inner.triangles.size();
  // The grown bounds of collision hulls (their seams: nearly coplanar
  // faces meeting at slits) abort TetGen in some orders of insertion where
  // others pass: the other switch sets are tried in turn (the tetrahedra
  // differ, the cells they label do not).
  TetgenResult tg;
  // Last, a tighter coplanarity tolerance (T, 1e-8 by default): TetGen takes
  // nearly coplanar faces of a grown union for coplanar ones and aborts.
  const std::vector<std::string> switches =
      equal ? std::vector<std::string>{"pYzQ"}
            : std::vector<std::string>{"pzQb/1", "pzQ", "pYzQb/1", "pYzQ", "pzQT1e-12", "pzQb/1T1e-10"};
  for (std::size_t k = 0; k < switches.size(); ++k) {
    try {
      const ProgressStage progress("decomposition: tetrahedralizing between the bounds (TetGen)");
      tg = run_tetgen(plc, h, switches[k].c_str());
      break;
    } catch (const Cancelled&) {
      throw;
    } catch (const std::runtime_error& e) {
      if (k + 1 < switches.size()) continue;
      throw std::runtime_error(std::string(e.what()) + " (TetGen switches " + std::to_string(switches.size()) +
                               " ways); with shape bounds the two surfaces may touch only in shared vertices, shared "
                               "edges and identical triangles");
    }
  }
  const InsideTest in_inner(inner), in_outer(outer);
  std::vector<std::array<int, 4>> kept;
  Decomposition<3> d;
  {
    ProgressStage labelling("decomposition: labelling the tetrahedra between the bounds");
    for (const auto& t : tg.tets) {
      labelling.step(&t - tg.tets.data(), static_cast<long long>(tg.tets.size()));
      const Vec3 c = 0.25 * (tg.points[t[0]] + tg.points[t[1]] + tg.points[t[2]] + tg.points[t[3]]);
      if (in_inner(c)) continue;
      kept.push_back(t);
      d.fine_in_outer.push_back(in_outer(c) ? 1 : 0);
    }
  }
  if (kept.empty()) throw std::runtime_error("decompose_3d_bounded: no free tetrahedra");
  std::vector<Vec3> points = compact_points(tg.points, kept);
  d.box_half_width = h;
  d.fine = simplicial_complex<3>(std::move(points), kept);
  finish_decomposition<3>(d, options.merge_cells);
  return d;
}

std::vector<std::vector<Vec3>> convex_pieces_3d(const TriangleMesh& mesh) {
  double extent = 0.0;
  for (const auto& v : mesh.vertices) extent = std::max(extent, v.cwiseAbs().maxCoeff());
  const double h = 2.0 * extent + 1.0;
  check_mesh_in_box(mesh, h, "convex_pieces_3d");
  TetgenResult tg = run_tetgen(mesh, h, "pYzQ");
  const InsideTest inside(mesh);
  std::vector<std::array<int, 4>> kept;
  for (const auto& t : tg.tets) {
    const Vec3 c = 0.25 * (tg.points[t[0]] + tg.points[t[1]] + tg.points[t[2]] + tg.points[t[3]]);
    if (inside(c)) kept.push_back(t);
  }
  if (kept.empty()) throw std::runtime_error("convex_pieces_3d: no tetrahedra inside the mesh");
  std::vector<Vec3> points = compact_points(tg.points, kept);
  const CellComplex<3> fine = simplicial_complex<3>(std::move(points), kept);
  std::vector<int> fine_to_coarse;
  const CellComplex<3> pieces = merge_convex_cells<3>(fine, fine_to_coarse);
  std::vector<std::vector<Vec3>> out;
  for (const auto& cell : pieces.cells) {
    out.emplace_back();
    for (int v : cell.vertices) out.back().push_back(pieces.points[v]);
  }
  return out;
}

}  // namespace caging

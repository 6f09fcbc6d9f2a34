// 3D free-space decomposition: TetGen tetrahedralization of the box minus the
// (normalized) mesh, outside tetrahedra kept by the generalized winding number.
#define TETLIBRARY
#include <tetgen.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <ctime>
#include <limits>
#include <memory>
#include <new>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "caging/decomposition.h"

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

TetgenResult run_tetgen(const TriangleMesh& mesh, double h, const char* switches_in) {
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

}  // namespace

Decomposition<3> decompose_3d(const TriangleMesh& mesh, const DecompositionOptions& options) {
  const double h = options.box_half_width;
  if (!std::isfinite(h) || !(h > 0.0))
    throw std::invalid_argument("decompose_3d: box_half_width must be positive and finite");
  if (mesh.vertices.size() < 4 || mesh.triangles.size() < 4)
    throw std::invalid_argument("decompose_3d: the mesh has too few vertices or triangles to be closed");
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3& v = mesh.vertices[i];
    if (!v.allFinite() || v.cwiseAbs().maxCoeff() >= h)
      throw std::invalid_argument("decompose_3d: mesh vertex " + std::to_string(i) +
                                  " is not finite or not strictly inside the box");
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k : mesh.triangles[t])
      if (k < 0 || k >= static_cast<int>(mesh.vertices.size()))
        throw std::invalid_argument("decompose_3d: triangle " + std::to_string(t) + " has a vertex index out of range");

  // Y: keep the input surfaces (box faces and mesh triangles) unsplit, so no
  // Steiner point lands on the box; Steiner points only in the interior.
  TetgenResult tg = run_tetgen(mesh, h, "pYzQ");

  // Keep the tetrahedra outside the object. Centroids lie strictly inside a
  // tetrahedron, never on the surface, so the winding number is far from 1/2.
  std::vector<std::array<int, 4>> kept;
  kept.reserve(tg.tets.size());
  for (const auto& t : tg.tets) {
    const Vec3 c = 0.25 * (tg.points[t[0]] + tg.points[t[1]] + tg.points[t[2]] + tg.points[t[3]]);
    const bool outside_bbox = (c.array() < lo.array()).any() || (c.array() > hi.array()).any();
    // |w| so that an inward-oriented mesh still gives the right partition.
    if (outside_bbox || std::abs(winding_number(mesh, c)) < 0.5) kept.push_back(t);
  }
  if (kept.empty()) throw std::runtime_error("decompose_3d: no free tetrahedra (is the mesh outward-oriented?)");

  // Drop points used only by object tetrahedra (they lie inside the object);
  // the rest keep their order: 8 box corners, the mesh vertices, Steiner points.
  std::vector<int> remap(tg.points.size(), -1);
  for (const auto& t : kept)
    for (int k : t) remap[k] = 0;
  std::vector<Vec3> points;
  for (std::size_t i = 0; i < tg.points.size(); ++i) {
    if (remap[i] < 0) continue;
    remap[i] = static_cast<int>(points.size());
    points.push_back(tg.points[i]);
  }
  for (auto& t : kept)
    for (int& k : t) k = remap[k];

  Decomposition<3> d;
  d.box_half_width = h;
  d.fine = simplicial_complex<3>(std::move(points), kept);
  finish_decomposition<3>(d, options.merge_cells);
  return d;
}

}  // namespace caging

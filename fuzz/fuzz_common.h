// Shared helpers of the libFuzzer targets: the contract every target checks is
// "a valid object or a caging::InputError, nothing else". Any other exception
// escapes LLVMFuzzerTestOneInput and aborts (libFuzzer reports it as a crash);
// an object that breaks the invariants of caging/object.h aborts too.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <unistd.h>
#include <utility>

#include "caging/support/error.h"
#include "caging/geometry/loaders.h"
#include "caging/geometry/object.h"

namespace caging::fuzz {

[[noreturn]] inline void fail(const char* what) {
  std::fprintf(stderr, "fuzz invariant violated: %s\n", what);
  std::abort();
}

inline void require(bool ok, const char* what) {
  if (!ok) fail(what);
}

/// The invariants a loaded object promises (caging/object.h), re-checked cheaply.
inline void check_object(const Object& o) {
  auto bounded = [](double v) { return std::isfinite(v) && std::abs(v) <= kMaxAbsCoordinate; };
  if (o.dimension == 2) {
    require(!o.polygons.empty(), "2D object without polygons");
    require(o.mesh.vertices.empty() && o.mesh.triangles.empty(), "2D object with a mesh");
    for (const auto& polygon : o.polygons) {
      require(polygon.size() >= 3, "polygon with fewer than 3 vertices");
      double area2 = 0.0;
      for (std::size_t j = 0; j < polygon.size(); ++j) {
        const auto& p = polygon[j];
        const auto& q = polygon[(j + 1) % polygon.size()];
        require(bounded(p.x()) && bounded(p.y()), "polygon vertex not finite or out of bounds");
        require(p != q, "repeated consecutive polygon vertex");
        area2 += p.x() * q.y() - q.x() * p.y();
      }
      require(std::isfinite(area2), "polygon area not finite");
    }
    // Holes and islands: levels, parents and orientation by level (object.h).
    for (const auto& ring : o.nested) {
      require(ring.points.size() >= 3, "nested ring with fewer than 3 vertices");
      require(ring.level >= 1, "nested ring at level 0");
      if (ring.level == 1) {
        require(ring.parent >= 0 && ring.parent < static_cast<int>(o.polygons.size()), "hole without its outline");
      } else {
        require(ring.parent >= 0 && ring.parent < static_cast<int>(o.nested.size()), "island without its hole");
        require(o.nested[static_cast<std::size_t>(ring.parent)].level == ring.level - 1, "parent not one level up");
      }
      double area2 = 0.0;
      for (std::size_t j = 0; j < ring.points.size(); ++j) {
        const auto& p = ring.points[j];
        const auto& q = ring.points[(j + 1) % ring.points.size()];
        require(bounded(p.x()) && bounded(p.y()), "nested ring vertex not finite or out of bounds");
        area2 += p.x() * q.y() - q.x() * p.y();
      }
      require(std::isfinite(area2), "nested ring area not finite");
    }
    return;
  }
  require(o.dimension == 3, "dimension neither 2 nor 3");
  require(o.polygons.empty() && o.nested.empty(), "3D object with polygons");
  const auto& m = o.mesh;
  require(!m.vertices.empty() && !m.triangles.empty(), "empty mesh");
  require(m.vertices.size() <= kMaxInputVertices, "too many vertices");
  for (const auto& v : m.vertices)
    require(bounded(v.x()) && bounded(v.y()) && bounded(v.z()), "mesh vertex not finite or out of bounds");
  const int nv = static_cast<int>(m.vertices.size());
  // Closed and consistently oriented: every directed edge once, and its reverse once.
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) require(t[k] >= 0 && t[k] < nv, "triangle index out of range");
    require(t[0] != t[1] && t[1] != t[2] && t[0] != t[2], "triangle with a repeated vertex");
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  }
  for (const auto& [edge, count] : directed) {
    require(count == 1, "directed edge used twice (non-manifold or inconsistent orientation)");
    const auto it = directed.find({edge.second, edge.first});
    require(it != directed.end() && it->second == 1, "open mesh (edge without its opposite)");
  }
}

/// Runs f; an InputError is a clean rejection, anything else propagates (and aborts).
template <class F>
void expect_object_or_input_error(F&& f) {
  try {
    f();
  } catch (const InputError&) {
  }
}

/// The fuzz input as the text (or bytes) a parser reads.
inline std::string input_text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// A loader of object text: parse_polygon_json, parse_off, parse_obj, parse_stl.
using ObjectParser = Object (*)(const std::string& text, const std::string& source);

/// The parsers' contract: `text` gives a valid object of `dimension`
/// (wrong_dimension says otherwise) or an InputError.
inline void expect_parsed_object(const std::string& text, ObjectParser parse, const char* source, int dimension,
                                 const char* wrong_dimension) {
  expect_object_or_input_error([&] {
    const Object o = parse(text, source);
    require(o.dimension == dimension, wrong_dimension);
    check_object(o);
  });
}

/// A private directory for the input files of this process, removed at exit.
class TempDir {
 public:
  TempDir() {
    const char* base = std::getenv("TMPDIR");
    std::string pattern = std::string(base && *base ? base : "/tmp") + "/caging_fuzz_XXXXXX";
    if (!mkdtemp(pattern.data())) fail("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] std::string file(const std::string& name) const { return (path_ / name).string(); }
  /// Writes bytes to NAME in the directory; returns the path.
  std::string write(const std::string& name, const std::uint8_t* data, std::size_t size) const {
    const std::string path = file(name);
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    out.close();
    if (!out) fail("cannot write the temporary input file");
    return path;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace caging::fuzz

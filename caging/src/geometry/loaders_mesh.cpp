// Mesh parsers: OFF, OBJ, STL (ASCII and binary). They only read and check
// syntax, counts, indices and values (with line numbers or byte offsets);
// the geometry and topology checks are in validate_mesh (mesh_validation.cpp).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "caging/support/error.h"
#include "support/text.h"
#include "caging/geometry/loaders.h"
#include "caging/geometry/pieces.h"

namespace caging {
namespace {

// Set while load_mesh_soup parses: the parsers then keep the triangles as
// read (syntax and limits still checked) instead of validating the mesh.
thread_local bool loading_soup = false;

void finish_mesh(Object& object, const MeshSourceInfo& info) {
  if (!loading_soup) validate_mesh(object, info);
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  return true;
}

// Shows a token in a message, shortened and without control characters.
std::string show(std::string_view token) {
  std::string out(token.substr(0, 40));
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  if (token.size() > 40) out += "...";
  return "'" + out + "'";
}

/// Splits text into lines (1-based numbers) and lines into whitespace tokens.
class Lines {
 public:
  Lines(std::string_view text, bool hash_comments) : text_(text), comments_(hash_comments) {}

  /// The next line with at least one token; false at the end of the text.
  bool next(std::vector<std::string_view>& tokens) {
    while (pos_ < text_.size()) {
      const std::size_t end = std::min(text_.find('\n', pos_), text_.size());
      std::string_view line = text_.substr(pos_, end - pos_);
      pos_ = end + 1;
      ++line_;
      if (comments_) {
        const auto hash = line.find('#');
        if (hash != std::string_view::npos) line = line.substr(0, hash);
      }
      tokens.clear();
      std::size_t i = 0;
      while (i < line.size()) {
        while (i < line.size() && is_space(line[i])) ++i;
        const std::size_t start = i;
        while (i < line.size() && !is_space(line[i])) ++i;
        if (i > start) tokens.push_back(line.substr(start, i - start));
      }
      if (!tokens.empty()) return true;
    }
    return false;
  }
  [[nodiscard]] long long line() const { return line_; }
  [[nodiscard]] std::string where() const { return " (line " + std::to_string(line_) + ")"; }

 private:
  std::string_view text_;
  bool comments_;
  std::size_t pos_ = 0;
  long long line_ = 0;
};

/// Parses a whole token as a double. "nan", "inf" parse (and are rejected by the
/// caller as not finite); overflow gives +-inf.
bool parse_double(std::string_view token, double& out) {
  if (!token.empty() && token[0] == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const char* begin = token.data();
  const char* end = begin + token.size();
  const auto result = std::from_chars(begin, end, out, std::chars_format::general);
  if (result.ptr != end) return false;
  if (result.ec == std::errc::result_out_of_range) {
    const std::string copy(token);
    out = std::strtod(copy.c_str(), nullptr);  // +-HUGE_VAL on overflow, 0 or subnormal on underflow
    return true;
  }
  return result.ec == std::errc();
}

bool parse_integer(std::string_view token, long long& out) {
  if (!token.empty() && token[0] == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  const auto result = std::from_chars(token.data(), end, out);
  return result.ptr == end && result.ec == std::errc();
}

/// Checks one coordinate value; throws with the vertex name and position.
void check_coordinate(const std::string& source, double v, const std::string& vertex, int axis,
                      const std::string& where) {
  if (!std::isfinite(v)) throw_input_error(source, vertex + " coordinate " + kAxisName[axis] + " is not finite" + where);
  if (std::abs(v) > kMaxAbsCoordinate)
    throw_input_error(source, vertex + " coordinate " + kAxisName[axis] + " is " + round_trip_number(v) + ", beyond the limit |" +
                                  kAxisName[axis] + "| <= 1e12" + where);
}

/// Checks the triangle limit before a face of k vertices is added.
void check_triangle_limit(const std::string& source, std::size_t triangles, std::size_t k, const std::string& where) {
  if (triangles + (k - 2) > kMaxInputFaces)
    throw_input_error(source, "more than " + std::to_string(kMaxInputFaces) + " triangles, above the limit" + where);
}

/// Polygons with more vertices than this are fan-triangulated without the ear
/// search (its cost grows with the cube of the size in the worst case).
constexpr std::size_t kMaxEarClippedPolygon = 64;

/// Triangulates one polygon face (vertex indices into `vertices`). A convex face
/// is fanned; a non-convex one, or one with collinear vertices (where a fan makes
/// zero-area triangles and leaves the mesh open), is ear-clipped in the
/// coordinate plane most parallel to it, with exact orientation tests. A face that
/// is degenerate or not simple in that plane is fanned as written, and
/// validate_mesh reports what is wrong with it.
void triangulate_polygon(const std::vector<int>& face, const std::vector<Vec3>& vertices,
                         std::vector<std::array<int, 3>>& out) {
  const std::size_t k = face.size();
  auto fan = [&] {
    for (std::size_t j = 1; j + 1 < k; ++j) out.push_back({face[0], face[j], face[j + 1]});
  };
  if (k == 3 || k > kMaxEarClippedPolygon) return fan();
  for (const int v : face)
    if (v < 0 || static_cast<std::size_t>(v) >= vertices.size()) return fan();  // validate_mesh names the index

  // Newell's normal: its largest component picks the projection plane and the sign the orientation.
  Vec3 normal = Vec3::Zero();
  for (std::size_t j = 0; j < k; ++j) {
    const Vec3& p = vertices[static_cast<std::size_t>(face[j])];
    const Vec3& q = vertices[static_cast<std::size_t>(face[(j + 1) % k])];
    normal +=
        Vec3((p.y() - q.y()) * (p.z() + q.z()), (p.z() - q.z()) * (p.x() + q.x()), (p.x() - q.x()) * (p.y() + q.y()));
  }
  int axis = 0;
  normal.cwiseAbs().maxCoeff(&axis);
  if (!(std::abs(normal[axis]) > 0)) return fan();
  const int u = (axis + 1) % 3;
  const int w = (axis + 2) % 3;
  const bool counterclockwise = normal[axis] > 0;
  using Point2 = CGAL::Exact_predicates_inexact_constructions_kernel::Point_2;
  std::vector<Point2> p;
  p.reserve(k);
  for (const int v : face) {
    const Vec3& x = vertices[static_cast<std::size_t>(v)];
    p.emplace_back(x[u], x[w]);
  }
  // +1: a left turn in the polygon's own orientation, 0: collinear, -1: a right turn.
  auto turn = [&](std::size_t a, std::size_t b, std::size_t c) {
    const int o = static_cast<int>(CGAL::orientation(p[a], p[b], p[c]));
    return counterclockwise ? o : -o;
  };
  std::vector<std::size_t> ring(k);
  for (std::size_t j = 0; j < k; ++j) ring[j] = j;
  bool convex = true;
  for (std::size_t j = 0; j < k && convex; ++j) convex = turn((j + k - 1) % k, j, (j + 1) % k) > 0;
  if (convex) return fan();

  std::vector<std::array<int, 3>> ears;
  while (ring.size() > 3) {
    const std::size_t n = ring.size();
    bool clipped = false;
    for (std::size_t j = 0; j < n && !clipped; ++j) {
      const std::size_t a = ring[(j + n - 1) % n], b = ring[j], c = ring[(j + 1) % n];
      if (turn(a, b, c) <= 0) continue;
      // An ear: no other vertex inside or on the triangle (that also keeps a
      // collinear vertex from ending up in a zero-area triangle).
      bool empty = true;
      for (std::size_t m = 0; m < n && empty; ++m) {
        const std::size_t x = ring[m];
        if (x == a || x == b || x == c) continue;
        if (turn(a, b, x) >= 0 && turn(b, c, x) >= 0 && turn(c, a, x) >= 0) empty = false;
      }
      if (!empty) continue;
      ears.push_back({face[a], face[b], face[c]});
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(j));
      clipped = true;
    }
    if (!clipped) return fan();  // not simple in this projection
  }
  if (turn(ring[0], ring[1], ring[2]) <= 0) return fan();
  ears.push_back({face[ring[0]], face[ring[1]], face[ring[2]]});
  out.insert(out.end(), ears.begin(), ears.end());
}

/// Appends the triangulation of a face; enforces the triangle limit.
void add_face(const std::string& source, const std::vector<int>& face, long long face_number, Object& object,
              MeshSourceInfo& info, const std::string& where) {
  check_triangle_limit(source, object.mesh.triangles.size(), face.size(), where);
  const std::size_t before = object.mesh.triangles.size();
  triangulate_polygon(face, object.mesh.vertices, object.mesh.triangles);
  info.triangle_face.resize(info.triangle_face.size() + (object.mesh.triangles.size() - before), face_number);
}

/// Skips a UTF-8 byte-order mark (Windows editors write one) at the start of a text file.
std::string_view without_bom(const std::string& text) {
  std::string_view view(text);
  if (view.size() >= 3 && view.substr(0, 3) == "\xEF\xBB\xBF") view.remove_prefix(3);
  return view;
}

Object new_mesh_object(const std::string& source) {
  Object object;
  object.dimension = 3;
  object.source = source;
  return object;
}

std::uint32_t read_u32(const std::string& bytes, std::size_t offset) {
  std::uint32_t v = 0;
  for (int k = 3; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(bytes[offset + static_cast<std::size_t>(k)]);
  return v;
}

float read_f32(const std::string& bytes, std::size_t offset) {
  const std::uint32_t bits = read_u32(bytes, offset);
  float f;
  static_assert(sizeof f == sizeof bits);
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

Object parse_binary_stl(const std::string& bytes, const std::string& source) {
  const std::uint64_t size = bytes.size();
  if (size < 84)
    throw_input_error(source, "binary STL is truncated: " + std::to_string(size) +
                                  " bytes, but the header alone needs 84 (byte offset " + std::to_string(size) + ")");
  const std::uint64_t count = read_u32(bytes, 80);
  // What the size says, when it is a whole number of 50-byte triangle records.
  // What the size says, when it holds a whole, non-zero number of 50-byte records.
  const std::uint64_t records = (size - 84) / 50;
  const bool whole_records = (size - 84) % 50 == 0 && records > 0 && records != count;
  const std::string size_says =
      whole_records ? "; the size fits " + std::to_string(records) + " triangles, so the header's count is wrong" : "";
  const std::string cut_says = whole_records ? "; the data holds exactly " + std::to_string(records) +
                                                   " whole triangles (a wrong count in the header, or a file cut "
                                                   "between two triangles)"
                                             : "";
  if (count == 0)
    throw_input_error(source, "no faces: the binary STL header declares 0 triangles" +
                                  (size > 84 ? ", but the file has " + std::to_string(size - 84) +
                                                   " bytes after the header" + size_says
                                             : std::string()) +
                                  " (byte offset 80)");
  const std::uint64_t expected = 84 + 50 * count;
  if (expected != size) {
    if (size < expected) {
      const std::uint64_t inside = (size - 84) / 50;
      throw_input_error(source, "binary STL is truncated: the header declares " + std::to_string(count) +
                                    " triangles, which need 84 + 50 * " + std::to_string(count) + " = " +
                                    std::to_string(expected) + " bytes, but the file has " + std::to_string(size) +
                                    " bytes and ends " + ((size - 84) % 50 == 0 ? "before" : "inside") + " triangle " +
                                    std::to_string(inside) + cut_says + " (byte offset " + std::to_string(size) + ")");
    }
    throw_input_error(source, "binary STL has trailing bytes: the header declares " + std::to_string(count) +
                                  " triangles, which need 84 + 50 * " + std::to_string(count) + " = " +
                                  std::to_string(expected) + " bytes, but the file has " + std::to_string(size) +
                                  size_says + " (byte offset " + std::to_string(expected) + ")");
  }
  if (count > kMaxInputFaces)
    throw_input_error(source, "binary STL declares " + std::to_string(count) + " triangles, above the limit of " +
                                  std::to_string(kMaxInputFaces) + " (byte offset 80)");

  Object object = new_mesh_object(source);
  MeshSourceInfo info;
  info.position_word = "byte offset";
  info.face_word = "facet";
  info.vertices_by_position = true;
  object.mesh.vertices.reserve(3 * count);
  object.mesh.triangles.reserve(count);
  info.face_position.reserve(count);
  for (std::uint64_t t = 0; t < count; ++t) {
    const std::size_t base = static_cast<std::size_t>(84 + 50 * t);
    info.face_position.push_back(static_cast<long long>(base));
    for (int k = 0; k < 3; ++k) {
      Vec3 p;
      for (int c = 0; c < 3; ++c) {
        const std::size_t offset = base + 12 + 12 * static_cast<std::size_t>(k) + 4 * static_cast<std::size_t>(c);
        p[c] = static_cast<double>(read_f32(bytes, offset));
        check_coordinate(source, p[c], "facet " + std::to_string(t) + " vertex " + std::to_string(k), c,
                         " (byte offset " + std::to_string(offset) + ")");
      }
      object.mesh.vertices.push_back(p);
    }
    const int v0 = static_cast<int>(3 * t);
    object.mesh.triangles.push_back({v0, v0 + 1, v0 + 2});
  }
  finish_mesh(object, info);
  return object;
}

Object parse_ascii_stl(const std::string& text, const std::string& source) {
  Object object = new_mesh_object(source);
  MeshSourceInfo info;
  info.face_word = "facet";
  info.vertices_by_position = true;
  Lines lines(without_bom(text), false);
  std::vector<std::string_view> tokens;
  long long facet = 0;
  bool in_solid = false;

  auto expect_line = [&](const char* what, const char* context) {
    if (!lines.next(tokens))
      throw_input_error(source, std::string("file ends ") + context + ", expected '" + what + "'" + lines.where());
  };

  while (lines.next(tokens)) {
    if (!in_solid) {
      if (!iequals(tokens[0], "solid"))
        throw_input_error(source, "expected 'solid', got " + show(tokens[0]) + lines.where());
      in_solid = true;
      continue;
    }
    if (iequals(tokens[0], "endsolid")) {
      in_solid = false;
      continue;
    }
    if (!iequals(tokens[0], "facet"))
      throw_input_error(source, "expected 'facet' or 'endsolid', got " + show(tokens[0]) + lines.where());
    const std::string name = "facet " + std::to_string(facet);
    const long long facet_line = lines.line();
    if (tokens.size() != 5 || !iequals(tokens[1], "normal"))
      throw_input_error(source, name + ": expected 'facet normal nx ny nz'" + lines.where());
    for (int c = 0; c < 3; ++c) {
      double ignored;
      if (!parse_double(tokens[2 + static_cast<std::size_t>(c)], ignored))
        throw_input_error(source, name + ": normal " + kAxisName[c] + " " + show(tokens[2 + static_cast<std::size_t>(c)]) +
                                      " is not a number" + lines.where());
    }
    expect_line("outer loop", ("inside " + name).c_str());
    if (tokens.size() != 2 || !iequals(tokens[0], "outer") || !iequals(tokens[1], "loop"))
      throw_input_error(source, name + ": expected 'outer loop', got " + show(tokens[0]) + lines.where());
    std::vector<int> face;
    while (true) {
      expect_line("vertex' or 'endloop", ("inside " + name).c_str());
      if (iequals(tokens[0], "endloop")) break;
      if (!iequals(tokens[0], "vertex"))
        throw_input_error(source, name + ": expected 'vertex' or 'endloop', got " + show(tokens[0]) + lines.where());
      const std::string vname = name + " vertex " + std::to_string(face.size());
      if (tokens.size() != 4)
        throw_input_error(source, vname + ": expected 'vertex x y z' with 3 coordinates, got " +
                                      std::to_string(tokens.size() - 1) + lines.where());
      Vec3 p;
      for (int c = 0; c < 3; ++c) {
        const auto token = tokens[1 + static_cast<std::size_t>(c)];
        if (!parse_double(token, p[c]))
          throw_input_error(
              source, vname + " coordinate " + kAxisName[c] + ": " + show(token) + " is not a number" + lines.where());
        check_coordinate(source, p[c], vname, c, lines.where());
      }
      if (object.mesh.vertices.size() >= 3 * kMaxInputVertices)
        throw_input_error(source,
                          "more than " + std::to_string(kMaxInputFaces) + " facets, above the limit" + lines.where());
      face.push_back(static_cast<int>(object.mesh.vertices.size()));
      object.mesh.vertices.push_back(p);
    }
    if (face.size() < 3)
      throw_input_error(
          source, name + " has " + std::to_string(face.size()) + " vertices; a facet needs at least 3" + lines.where());
    expect_line("endfacet", ("inside " + name).c_str());
    if (!iequals(tokens[0], "endfacet"))
      throw_input_error(source, name + ": expected 'endfacet', got " + show(tokens[0]) + lines.where());
    info.face_position.push_back(facet_line);
    add_face(source, face, facet, object, info, lines.where());
    ++facet;
  }
  if (in_solid)
    throw_input_error(source, "file ends before 'endsolid', after " + std::to_string(facet) +
                                  (facet == 1 ? " facet" : " facets") + lines.where());
  if (facet == 0) throw_input_error(source, "no faces (no 'facet' in the ASCII STL)");
  finish_mesh(object, info);
  return object;
}

}  // namespace

Object parse_off(const std::string& text, const std::string& source) {
  Lines lines(without_bom(text), true);
  std::vector<std::string_view> tokens;
  if (!lines.next(tokens)) throw_input_error(source, "file is empty");

  // Header: "OFF" (or COFF/NOFF/CNOFF, whose vertex lines carry extra values),
  // with the counts on the same line or the next one.
  const std::string_view keyword = tokens[0];
  const bool extras = iequals(keyword, "COFF") || iequals(keyword, "NOFF") || iequals(keyword, "CNOFF");
  if (!iequals(keyword, "OFF") && !extras)
    throw_input_error(source,
                      "not an OFF file: expected 'OFF' on the first line, got " + show(keyword) + lines.where());
  if (tokens.size() >= 2 && iequals(tokens[1], "BINARY"))
    throw_input_error(source, "binary OFF is not supported (only ASCII OFF)" + lines.where());
  std::vector<std::string_view> counts(tokens.begin() + 1, tokens.end());
  if (counts.empty()) {
    if (!lines.next(tokens))
      throw_input_error(source, "file ends after 'OFF': the vertex and face counts are missing" + lines.where());
    counts = tokens;
  }
  if (counts.size() < 2 || counts.size() > 3)
    throw_input_error(source, "expected the counts 'vertices faces edges' after 'OFF', got " +
                                  std::to_string(counts.size()) + " values" + lines.where());
  long long nv = 0;
  long long nf = 0;
  if (!parse_integer(counts[0], nv))
    throw_input_error(source, "vertex count " + show(counts[0]) + " is not an integer" + lines.where());
  if (!parse_integer(counts[1], nf))
    throw_input_error(source, "face count " + show(counts[1]) + " is not an integer" + lines.where());
  if (counts.size() == 3) {
    long long ne = 0;
    if (!parse_integer(counts[2], ne))
      throw_input_error(source, "edge count " + show(counts[2]) + " is not an integer" + lines.where());
  }
  if (nv < 0) throw_input_error(source, "negative vertex count " + std::to_string(nv) + lines.where());
  if (nf < 0) throw_input_error(source, "negative face count " + std::to_string(nf) + lines.where());
  if (nv > static_cast<long long>(kMaxInputVertices))
    throw_input_error(source, "the header declares " + std::to_string(nv) + " vertices, above the limit of " +
                                  std::to_string(kMaxInputVertices) + lines.where());
  if (nf > static_cast<long long>(kMaxInputFaces))
    throw_input_error(source, "the header declares " + std::to_string(nf) + " faces, above the limit of " +
                                  std::to_string(kMaxInputFaces) + lines.where());
  if (nv == 0) throw_input_error(source, "no vertices (the header declares 0)" + lines.where());
  if (nf == 0) throw_input_error(source, "no faces (the header declares 0)" + lines.where());

  Object object = new_mesh_object(source);
  MeshSourceInfo info;
  object.mesh.vertices.reserve(static_cast<std::size_t>(nv));
  for (long long i = 0; i < nv; ++i) {
    const std::string name = "vertex " + std::to_string(i);
    if (!lines.next(tokens))
      throw_input_error(
          source, "file ends after " + std::to_string(i) + " of " + std::to_string(nv) + " vertices" + lines.where());
    if (tokens.size() < 3 || (!extras && tokens.size() != 3))
      throw_input_error(
          source, name + ": expected 3 coordinates, got " + std::to_string(tokens.size()) + " values" + lines.where());
    Vec3 p;
    for (int c = 0; c < 3; ++c) {
      const auto token = tokens[static_cast<std::size_t>(c)];
      if (!parse_double(token, p[c]))
        throw_input_error(source,
                          name + " coordinate " + kAxisName[c] + ": " + show(token) + " is not a number" + lines.where());
      check_coordinate(source, p[c], name, c, lines.where());
    }
    object.mesh.vertices.push_back(p);
  }
  std::vector<int> face;
  for (long long f = 0; f < nf; ++f) {
    const std::string name = "face " + std::to_string(f);
    if (!lines.next(tokens))
      throw_input_error(
          source, "file ends after " + std::to_string(f) + " of " + std::to_string(nf) + " faces" + lines.where());
    long long k = 0;
    if (!parse_integer(tokens[0], k))
      throw_input_error(source, name + ": vertex count " + show(tokens[0]) + " is not an integer" + lines.where());
    if (k < 3)
      throw_input_error(source, name + " has " + std::to_string(k) + (k == 1 ? " vertex" : " vertices") +
                                    "; a face needs at least 3" + lines.where());
    if (static_cast<long long>(tokens.size()) - 1 < k)
      throw_input_error(source, name + ": expected " + std::to_string(k) + " vertex indices, got " +
                                    std::to_string(tokens.size() - 1) + lines.where());
    face.clear();
    for (long long j = 0; j < k; ++j) {
      const auto token = tokens[static_cast<std::size_t>(1 + j)];
      long long index = 0;
      if (!parse_integer(token, index))
        throw_input_error(source, name + ": vertex index " + show(token) + " is not an integer" + lines.where());
      if (index < 0)
        throw_input_error(source, name + " has negative vertex index " + std::to_string(index) + lines.where());
      if (index >= nv)
        throw_input_error(source, name + " has vertex index " + std::to_string(index) + " out of range (" +
                                      std::to_string(nv) + " vertices, valid indices 0.." + std::to_string(nv - 1) +
                                      ")" + lines.where());
      face.push_back(static_cast<int>(index));
    }
    info.face_position.push_back(lines.line());
    add_face(source, face, f, object, info, lines.where());
  }
  if (lines.next(tokens))
    throw_input_error(source, "unexpected content after the last face: " + show(tokens[0]) + lines.where());
  finish_mesh(object, info);
  return object;
}

namespace {

// The 'o' (else 'g') groups of an OBJ file: which group each face is in.
class ObjGroups {
 public:
  void start(std::string_view keyword, const std::vector<std::string_view>& tokens, long long line) {
    Kind& kind = keyword == "o" ? objects_ : groups_;
    std::string name;
    for (std::size_t i = 1; i < tokens.size(); ++i) {
      if (i > 1) name += ' ';
      name += tokens[i];
    }
    // Appended piece by piece: GCC 12 reports a false -Wrestrict inside
    // operator+("'", std::string&&) once this is inlined into a larger unit.
    std::string label = "'";
    label.append(keyword).append(" ").append(show_name(name)).append("' (line ").append(std::to_string(line)).append(")");
    kind.names.push_back(std::move(label));
  }
  void add_face() {
    objects_.face_group.push_back(static_cast<int>(objects_.names.size()) - 1);
    groups_.face_group.push_back(static_cast<int>(groups_.names.size()) - 1);
  }
  /// Per file face its group (0-based; faces before the first statement are
  /// a group of their own), by 'o' statements if the file has any, else by 'g';
  /// and the groups' names. Empty groups are dropped.
  [[nodiscard]] std::pair<std::vector<int>, std::vector<std::string>> by_piece() const {
    const Kind& kind = objects_.names.empty() ? groups_ : objects_;
    std::vector<int> renumber(kind.names.size() + 1, -1);
    std::vector<int> face_group;
    std::vector<std::string> names;
    face_group.reserve(kind.face_group.size());
    for (const int g : kind.face_group) {
      int& r = renumber[static_cast<std::size_t>(g + 1)];
      if (r < 0) {
        r = static_cast<int>(names.size());
        names.push_back(g < 0 ? std::string("(the faces before the first group)") : kind.names[static_cast<std::size_t>(g)]);
      }
      face_group.push_back(r);
    }
    return {face_group, names};
  }

 private:
  struct Kind {
    std::vector<std::string> names;
    std::vector<int> face_group;
  };
  static std::string show_name(const std::string& name) { return name.size() > 40 ? name.substr(0, 40) + "..." : name; }
  Kind objects_;
  Kind groups_;
};

// The whole file as one mesh, as always; when that fails and the file's
// groups are closed pieces of their own (the hulls of a collision model),
// the object is the union of the pieces.
Object validate_obj_mesh(Object object, const MeshSourceInfo& info, const ObjGroups& groups) {
  if (loading_soup) return object;
  const auto [face_group, names] = groups.by_piece();
  if (names.size() < 2) {
    finish_mesh(object, info);
    return object;
  }
  try {
    Object whole = object;
    validate_mesh(whole, info);
    return whole;
  } catch (const InputError&) {
    std::vector<MeshPiece> pieces(names.size());
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      pieces[i].name = names[i];
      pieces[i].info = info;
      pieces[i].info.triangle_face.clear();
    }
    for (std::size_t t = 0; t < object.mesh.triangles.size(); ++t) {
      const long long f = info.triangle_face[t];
      MeshPiece& piece = pieces[static_cast<std::size_t>(face_group[static_cast<std::size_t>(f)])];
      piece.triangles.push_back(object.mesh.triangles[t]);
      piece.info.triangle_face.push_back(f);
    }
    // Groups that are not closed on their own are parts of one surface: the
    // whole file's message says what is wrong with it.
    for (const auto& piece : pieces)
      if (!closed_by_index(piece.triangles)) throw;
    return unite_mesh_pieces(object.mesh.vertices, pieces, object.source, "piece");
  }
}

}  // namespace

Object parse_obj(const std::string& text, const std::string& source) {
  Lines lines(without_bom(text), true);
  std::vector<std::string_view> tokens;
  Object object = new_mesh_object(source);
  MeshSourceInfo info;
  info.vertex_base = 1;
  struct PendingCheck {
    long long face;
    long long index;  // as written (positive, 1-based)
    long long line;
  };
  PendingCheck forward{-1, 0, 0};  // the first forward reference, checked at the end
  long long face_number = 0;
  std::vector<int> face;
  std::vector<int> polygon_indices;        // every face's vertex indices, 0-based
  std::vector<std::size_t> polygon_start;  // where each face starts in polygon_indices
  std::size_t triangle_count = 0;
  ObjGroups groups;

  while (lines.next(tokens)) {
    const std::string_view keyword = tokens[0];
    if (keyword == "o" || keyword == "g") {
      groups.start(keyword, tokens, lines.line());
    } else if (keyword == "v") {
      const std::string name = "vertex " + std::to_string(object.mesh.vertices.size() + 1);
      if (tokens.size() < 4)
        throw_input_error(source, name + ": expected 'v x y z', got " + std::to_string(tokens.size() - 1) +
                                      " coordinates" + lines.where());
      if (object.mesh.vertices.size() >= kMaxInputVertices)
        throw_input_error(
            source, "more than " + std::to_string(kMaxInputVertices) + " vertices, above the limit" + lines.where());
      Vec3 p;
      for (std::size_t c = 1; c < tokens.size(); ++c) {
        double value = 0;
        const int axis = static_cast<int>(c - 1);
        if (!parse_double(tokens[c], value))
          throw_input_error(source, name +
                                        (axis < 3 ? std::string(" coordinate ") + kAxisName[axis]
                                                  : std::string(" value ") + std::to_string(c)) +
                                        ": " + show(tokens[c]) + " is not a number" + lines.where());
        if (axis < 3) {
          check_coordinate(source, value, name, axis, lines.where());
          p[axis] = value;
        }
      }
      object.mesh.vertices.push_back(p);
    } else if (keyword == "f") {
      const std::string name = "face " + std::to_string(face_number);
      if (tokens.size() < 4)
        throw_input_error(source, name + " has " + std::to_string(tokens.size() - 1) +
                                      (tokens.size() == 2 ? " vertex" : " vertices") + "; a face needs at least 3" +
                                      lines.where());
      face.clear();
      const long long defined = static_cast<long long>(object.mesh.vertices.size());
      for (std::size_t j = 1; j < tokens.size(); ++j) {
        // v, v/vt, v//vn or v/vt/vn: only v is used, the others must be integers or empty.
        const std::string_view ref = tokens[j];
        std::array<std::string_view, 3> parts{};
        std::size_t count = 0;
        std::size_t start = 0;
        bool bad = false;
        while (true) {
          const std::size_t slash = ref.find('/', start);
          const std::string_view part = ref.substr(start, slash == std::string_view::npos ? ref.npos : slash - start);
          if (count == 3) {
            bad = true;
            break;
          }
          parts[count++] = part;
          if (slash == std::string_view::npos) break;
          start = slash + 1;
        }
        long long index = 0;
        if (!bad) bad = !parse_integer(parts[0], index);
        for (std::size_t q = 1; q < count && !bad; ++q) {
          long long ignored = 0;
          if (!parts[q].empty() && !parse_integer(parts[q], ignored)) bad = true;
        }
        if (bad)
          throw_input_error(source, name + ": bad vertex reference " + show(ref) +
                                        " (expected v, v/vt, v//vn or v/vt/vn with integer indices)" + lines.where());
        long long zero_based = 0;
        if (index == 0)
          throw_input_error(source,
                            name + " has vertex index 0, which is invalid (OBJ indices start at 1)" + lines.where());
        if (index < 0) {
          zero_based = defined + index;
          if (zero_based < 0)
            throw_input_error(source, name + " has relative vertex index " + std::to_string(index) +
                                          " out of range (only " + std::to_string(defined) +
                                          " vertices are defined before this line)" + lines.where());
        } else {
          zero_based = index - 1;
          if (zero_based >= static_cast<long long>(kMaxInputVertices))
            throw_input_error(source, name + " has vertex index " + std::to_string(index) +
                                          " out of range (above the vertex limit)" + lines.where());
          if (zero_based >= defined && forward.face < 0) forward = {face_number, index, lines.line()};
        }
        face.push_back(static_cast<int>(zero_based));
      }
      // Triangulated at the end: a face may refer to vertices defined after it.
      info.face_position.push_back(lines.line());
      check_triangle_limit(source, triangle_count, face.size(), lines.where());
      triangle_count += face.size() - 2;
      polygon_start.push_back(polygon_indices.size());
      polygon_indices.insert(polygon_indices.end(), face.begin(), face.end());
      groups.add_face();
      ++face_number;
    }
    // vt, vn, vp, s, l, p, usemtl, mtllib and other statements do not describe the solid: ignored.
  }
  // Forward references are legal in OBJ as long as the vertex exists somewhere.
  const long long total = static_cast<long long>(object.mesh.vertices.size());
  if (forward.face >= 0) {
    for (std::size_t f = 0; f < polygon_start.size(); ++f) {
      const std::size_t end = f + 1 < polygon_start.size() ? polygon_start[f + 1] : polygon_indices.size();
      for (std::size_t q = polygon_start[f]; q < end; ++q) {
        const int v = polygon_indices[q];
        if (v >= total)  // the first offending face of the file, with its own index
          throw_input_error(source, "face " + std::to_string(f) + " has vertex index " + std::to_string(v + 1) +
                                        " out of range (the file has " + std::to_string(total) +
                                        " vertices, valid indices 1.." + std::to_string(total) + " or -1..-" +
                                        std::to_string(total) + ") (line " + std::to_string(info.face_position[f]) +
                                        ")");
      }
    }
  }
  if (total == 0) throw_input_error(source, "no vertices (no 'v' lines)");
  if (face_number == 0) throw_input_error(source, "no faces (no 'f' lines)");
  object.mesh.triangles.reserve(triangle_count);
  info.triangle_face.reserve(triangle_count);
  for (std::size_t f = 0; f < polygon_start.size(); ++f) {
    const std::size_t end = f + 1 < polygon_start.size() ? polygon_start[f + 1] : polygon_indices.size();
    face.assign(polygon_indices.begin() + static_cast<std::ptrdiff_t>(polygon_start[f]),
                polygon_indices.begin() + static_cast<std::ptrdiff_t>(end));
    const std::size_t before = object.mesh.triangles.size();
    triangulate_polygon(face, object.mesh.vertices, object.mesh.triangles);
    info.triangle_face.resize(info.triangle_face.size() + (object.mesh.triangles.size() - before),
                              static_cast<long long>(f));
  }
  return validate_obj_mesh(std::move(object), info, groups);
}

Object parse_stl(const std::string& bytes, const std::string& source) {
  if (bytes.empty()) throw_input_error(source, "file is empty");
  // Binary when the size matches the header's triangle count. ASCII when it starts
  // with "solid" and looks like text: binary headers may also start with "solid",
  // but their float data has control bytes (NUL and others) that text never has.
  if (bytes.size() >= 84 && 84 + 50 * static_cast<std::uint64_t>(read_u32(bytes, 80)) == bytes.size())
    return parse_binary_stl(bytes, source);
  const std::string_view text = without_bom(bytes);
  std::size_t i = 0;
  while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  if (i == text.size()) throw_input_error(source, "file is empty (only whitespace)");
  const bool solid = text.size() - i >= 5 && iequals(text.substr(i, 5), "solid") &&
                     (text.size() - i == 5 || std::isspace(static_cast<unsigned char>(text[i + 5])));
  const bool looks_like_text = std::none_of(text.begin(), text.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return (u < 0x20 && !std::isspace(u)) || u == 0x7f;
  });
  if (solid && looks_like_text) return parse_ascii_stl(bytes, source);
  return parse_binary_stl(bytes, source);
}

Object load_mesh_soup(const std::string& path) {
  struct Guard {
    Guard() { loading_soup = true; }
    ~Guard() { loading_soup = false; }
    Guard(const Guard&) = delete;
    Guard& operator=(const Guard&) = delete;
  } guard;
  Object object = load_object(path);
  if (object.dimension != 3) throw_input_error(path, "--repair: for 3D meshes (.off, .obj, .stl) only");
  return object;
}

}  // namespace caging

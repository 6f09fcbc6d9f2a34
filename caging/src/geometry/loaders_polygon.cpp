// load_object (dispatch by extension), the 2D polygon JSON parser and the 2D
// validation. Topology decisions use exact predicates (CGAL Epick); every value
// is checked finite before it reaches CGAL.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "caging/support/error.h"
#include "caging/support/progress.h"
#include "support/text.h"
#include "caging/geometry/loaders.h"
#include "caging/geometry/mesh_booleans.h"
#include "geometry/polygon_nesting.h"

namespace caging {
namespace {

using json = nlohmann::json;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point2 = K::Point_2;
using Segment2 = K::Segment_2;

std::string lowercase_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string type_name(const json& value) {
  if (value.is_number()) return "a number";
  if (value.is_string()) return "a string";
  if (value.is_array()) return "an array";
  if (value.is_object()) return "an object";
  if (value.is_boolean()) return "a boolean";
  return "null";
}

// nlohmann reports the byte index (1-based) of the last character it read.
std::pair<std::size_t, std::size_t> line_and_column(const std::string& text, std::size_t byte) {
  const std::size_t index = std::min(byte == 0 ? 0 : byte - 1, text.size());
  std::size_t line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < index; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  return {line, index - line_start + 1};
}

// "[json.exception.parse_error.101] parse error at line 1, column 7: WHAT" -> "WHAT".
std::string parse_error_reason(const std::string& what) {
  const auto column = what.find("column ");
  if (column != std::string::npos) {
    const auto colon = what.find(": ", column);
    if (colon != std::string::npos) return what.substr(colon + 2);
  }
  const auto bracket = what.find("] ");
  return bracket == std::string::npos ? what : what.substr(bracket + 2);
}

struct TooDeep {};
struct TooMany {};
struct DuplicateKey {
  std::string key;
  std::size_t ordinal;  // among all the keys of the text, 0-based
};

// Byte offset of the ordinal-th object key of a JSON text (a string followed
// by ':'), or npos. The parser callback knows no positions, but it sees keys
// in textual order, so counting them finds the duplicate.
std::size_t key_offset(const std::string& text, std::size_t ordinal) {
  std::size_t count = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '"') continue;
    const std::size_t start = i;
    for (++i; i < text.size() && text[i] != '"'; ++i)
      if (text[i] == '\\') ++i;
    std::size_t j = i + 1;
    while (j < text.size() && std::isspace(static_cast<unsigned char>(text[j]))) ++j;
    if (j < text.size() && text[j] == ':' && count++ == ordinal) return start;
  }
  return std::string::npos;
}

constexpr int kMaxJsonDepth = 16;
// A vertex is an array of two numbers (3 JSON values), a polygon one more per at least 3
// vertices: below 3.34 values per vertex. This only bounds memory; counts are checked later.
constexpr std::size_t kMaxJsonValues = 4 * kMaxInputVertices + 1000;

}  // namespace

json parse_input_json(const std::string& text, const std::string& source) {
  std::vector<std::set<std::string>> keys;
  std::size_t values = 0;
  std::size_t key_count = 0;
  json::parser_callback_t callback = [&](int depth, json::parse_event_t event, json& parsed) {
    if (depth > kMaxJsonDepth) throw TooDeep{};
    switch (event) {
      case json::parse_event_t::object_start:
        if (++values > kMaxJsonValues) throw TooMany{};
        keys.emplace_back();
        break;
      case json::parse_event_t::object_end:
        if (!keys.empty()) keys.pop_back();
        break;
      case json::parse_event_t::array_start:
      case json::parse_event_t::value:
        if (++values > kMaxJsonValues) throw TooMany{};
        break;
      case json::parse_event_t::key:
        if (!keys.empty() && parsed.is_string() && !keys.back().insert(parsed.get<std::string>()).second)
          throw DuplicateKey{parsed.get<std::string>(), key_count};
        ++key_count;
        break;
      default:
        break;
    }
    return true;
  };
  try {
    return json::parse(text, callback, /*allow_exceptions=*/true, /*ignore_comments=*/false);
  } catch (const json::parse_error& e) {
    const auto [line, column] = line_and_column(text, e.byte);
    throw_input_error(source, "malformed JSON: " + parse_error_reason(e.what()) + " (line " + std::to_string(line) +
                                  ", column " + std::to_string(column) + ")");
  } catch (const TooDeep&) {
    throw_input_error(source, "JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
  } catch (const TooMany&) {
    throw_input_error(source, "too many JSON values: more than " + std::to_string(kMaxJsonValues) + " (the limit is " +
                                  std::to_string(kMaxInputVertices) + " vertices)");
  } catch (const DuplicateKey& d) {
    std::string where;
    if (const std::size_t at = key_offset(text, d.ordinal); at != std::string::npos) {
      const auto [line, column] = line_and_column(text, at + 1);
      where = " (line " + std::to_string(line) + ", column " + std::to_string(column) + ")";
    }
    throw_input_error(source, "duplicate key \"" + d.key + "\"" + where);
  } catch (const json::out_of_range& e) {
    // Number overflow ("1e400"): the value would be infinite. Locate the token.
    const std::string what = e.what();
    const auto open = what.find('\'');
    const auto close = open == std::string::npos ? open : what.find('\'', open + 1);
    if (close != std::string::npos) {
      const std::string token = what.substr(open + 1, close - open - 1);
      const auto at = text.find(token);
      std::string where;
      if (at != std::string::npos) {
        const auto [line, column] = line_and_column(text, at + 1);
        where = " (line " + std::to_string(line) + ", column " + std::to_string(column) + ")";
      }
      throw_input_error(source, "number " + token + " is not finite (it overflows a double)" + where);
    }
    throw_input_error(source, std::string("malformed JSON: ") + e.what());
  } catch (const json::exception& e) {
    throw_input_error(source, std::string("malformed JSON: ") + e.what());
  }
}

namespace {

// --- 2D validation helpers -------------------------------------------------

struct Box2 {
  double xmin, ymin, xmax, ymax;
  [[nodiscard]] bool contains(const Box2& o) const {
    return xmin <= o.xmin && ymin <= o.ymin && o.xmax <= xmax && o.ymax <= ymax;
  }
};

Box2 bounding_box(const std::vector<Vec2>& points) {
  Box2 box{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
           -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const auto& p : points) {
    box.xmin = std::min(box.xmin, p.x());
    box.ymin = std::min(box.ymin, p.y());
    box.xmax = std::max(box.xmax, p.x());
    box.ymax = std::max(box.ymax, p.y());
  }
  return box;
}

std::string list_numbers(const std::vector<std::size_t>& numbers) {
  std::string out;
  const std::size_t shown = std::min<std::size_t>(numbers.size(), 10);
  for (std::size_t i = 0; i < shown; ++i) out += (i ? ", " : "") + std::to_string(numbers[i]);
  if (numbers.size() > shown) out += ", ...";
  return out;
}

// How two intersecting segments meet: "cross" (proper), "overlap" (collinear) or "touch".
std::string contact_kind(const Segment2& a, const Segment2& b) {
  const auto o1 = CGAL::orientation(a.source(), a.target(), b.source());
  const auto o2 = CGAL::orientation(a.source(), a.target(), b.target());
  const auto o3 = CGAL::orientation(b.source(), b.target(), a.source());
  const auto o4 = CGAL::orientation(b.source(), b.target(), a.target());
  if (o1 == CGAL::COLLINEAR && o2 == CGAL::COLLINEAR) {
    // Collinear: they overlap along a piece, or only touch at an endpoint. The
    // intersection of collinear segments is made of input points: exact.
    const auto meet = CGAL::intersection(a, b);
    return meet && boost::get<Segment2>(&*meet) != nullptr ? "overlap" : "touch";
  }
  if (o1 * o2 < 0 && o3 * o4 < 0) return "cross";
  return "touch";
}

struct EdgeRef {
  std::size_t polygon;
  std::size_t edge;  // index into the deduplicated polygon: segment (edge, edge + 1)
};

}  // namespace

// ---------------------------------------------------------------------------

namespace {

// A FIFO or a device would block or never end: only regular files are read.
void require_regular_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (ec || !fs::exists(status)) throw_input_error(path, "file does not exist");
  if (fs::is_directory(status)) throw_input_error(path, "is a directory, not a file");
  if (!fs::is_regular_file(status)) throw_input_error(path, "is not a regular file");
}

}  // namespace

std::string read_input_file(const std::string& path) {
  namespace fs = std::filesystem;
  require_regular_file(path);
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) throw_input_error(path, "cannot read the file size: " + ec.message());
  if (size == 0) throw_input_error(path, "file is empty");
  if (size > kMaxInputFileBytes)
    throw_input_error(path, "file is " + std::to_string(size) + " bytes, above the limit of " +
                                std::to_string(kMaxInputFileBytes) + " bytes (256 MiB)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_input_error(path, "cannot open the file for reading");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (static_cast<std::uintmax_t>(in.gcount()) != size)
    throw_input_error(path, "could not read the whole file (read " + std::to_string(in.gcount()) + " of " +
                                std::to_string(size) + " bytes)");
  return bytes;
}

Object load_object(const std::string& path) {
  require_regular_file(path);  // before the extension, so a missing file says so

  const std::string ext = lowercase_extension(path);
  if (ext != ".json" && ext != ".off" && ext != ".obj" && ext != ".stl")
    throw_input_error(path, "unknown file extension '" + ext +
                                "' (expected .json for 2D polygons, or .off, .obj, .stl for 3D meshes)");

  const ProgressStage progress("loading " + path);
  const std::string bytes = read_input_file(path);
  if (ext == ".json") return parse_polygon_json(bytes, path);
  if (ext == ".off") return parse_off(bytes, path);
  if (ext == ".obj") return parse_obj(bytes, path);
  return parse_stl(bytes, path);
}

Object parse_polygon_json(const std::string& text, const std::string& source) {
  if (std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isspace(c); }))
    throw_input_error(source, "file is empty");
  const json doc = parse_input_json(text, source);

  if (!doc.is_object())
    throw_input_error(source, "expected a JSON object {\"dimension\": 2, \"polygons\": [...]} at the top level, got " +
                                  type_name(doc));
  for (const auto& item : doc.items()) {
    if (item.key() != "dimension" && item.key() != "polygons")
      throw_input_error(source, "unknown key \"" + item.key() + "\" (allowed keys: \"dimension\", \"polygons\")");
  }
  if (!doc.contains("dimension")) throw_input_error(source, "missing key \"dimension\" (must be 2)");
  if (!doc.contains("polygons")) throw_input_error(source, "missing key \"polygons\"");

  const json& dimension = doc["dimension"];
  if (!dimension.is_number())
    throw_input_error(source, "\"dimension\" must be the number 2, got " + type_name(dimension));
  const double dim = dimension.get<double>();
  if (dim != 2.0)
    throw_input_error(source, "\"dimension\" is " + dimension.dump() +
                                  ", but polygon files are 2D (dimension 2); 3D objects are OFF, OBJ or STL meshes");

  const json& polygons = doc["polygons"];
  if (!polygons.is_array())
    throw_input_error(source, "\"polygons\" must be an array of polygons, got " + type_name(polygons));
  if (polygons.empty()) throw_input_error(source, "no polygons (\"polygons\" is empty)");

  std::size_t total = 0;
  for (std::size_t i = 0; i < polygons.size(); ++i) {
    const json& polygon = polygons[i];
    if (!polygon.is_array())
      throw_input_error(source, "polygon " + std::to_string(i) + " must be an array of [x, y] vertices, got " +
                                    type_name(polygon) + " (at /polygons/" + std::to_string(i) + ")");
    total += polygon.size();
  }
  if (total > kMaxInputVertices)
    throw_input_error(source,
                      std::to_string(total) + " vertices, above the limit of " + std::to_string(kMaxInputVertices));

  Object object;
  object.dimension = 2;
  object.source = source;
  object.polygons.resize(polygons.size());
  for (std::size_t i = 0; i < polygons.size(); ++i) {
    const json& polygon = polygons[i];
    auto& out = object.polygons[i];
    out.reserve(polygon.size());
    for (std::size_t j = 0; j < polygon.size(); ++j) {
      const json& vertex = polygon[j];
      const std::string where = " (at /polygons/" + std::to_string(i) + "/" + std::to_string(j) + ")";
      const std::string name = "polygon " + std::to_string(i) + " vertex " + std::to_string(j);
      if (!vertex.is_array() || vertex.size() != 2)
        throw_input_error(source, name + " must be an array [x, y] of two numbers, got " +
                                      (vertex.is_array() ? "an array of " + std::to_string(vertex.size()) + " values"
                                                         : type_name(vertex)) +
                                      where);
      Vec2 p;
      for (int c = 0; c < 2; ++c) {
        const json& value = vertex[static_cast<std::size_t>(c)];
        if (!value.is_number())
          throw_input_error(
              source, name + " coordinate " + (c ? "y" : "x") + " must be a number, got " + type_name(value) + where);
        p[c] = value.get<double>();
      }
      out.push_back(p);
    }
  }
  validate_polygons(object);
  return object;
}

namespace {

// Counts, finite and bounded values (before anything else: nothing
// non-finite may reach CGAL), at least 3 vertices each, a size above the
// limit. Returns the vertex count.
std::size_t check_polygon_values(const std::string& source, const std::vector<std::vector<Vec2>>& polygons) {
  std::size_t total = 0;
  for (const auto& polygon : polygons) total += polygon.size();
  if (total > kMaxInputVertices)
    throw_input_error(source,
                      std::to_string(total) + " vertices, above the limit of " + std::to_string(kMaxInputVertices));

  for (std::size_t i = 0; i < polygons.size(); ++i) {
    for (std::size_t j = 0; j < polygons[i].size(); ++j) {
      for (int c = 0; c < 2; ++c) {
        const double v = polygons[i][j][c];
        const std::string name =
            "polygon " + std::to_string(i) + " vertex " + std::to_string(j) + " coordinate " + (c ? "y" : "x");
        if (!std::isfinite(v)) throw_input_error(source, name + " is not finite");
        if (std::abs(v) > kMaxAbsCoordinate)
          throw_input_error(source, name + " is " + round_trip_number(v) + ", beyond the limit |" + (c ? "y" : "x") + "| <= 1e12");
      }
    }
  }
  for (std::size_t i = 0; i < polygons.size(); ++i) {
    if (polygons[i].size() < 3)
      throw_input_error(source, "polygon " + std::to_string(i) + " has " + std::to_string(polygons[i].size()) +
                                    (polygons[i].size() == 1 ? " vertex" : " vertices") +
                                    "; a polygon needs at least 3");
  }
  {
    Box2 box{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
             -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    for (const auto& polygon : polygons) {
      const Box2 b = bounding_box(polygon);
      box = {std::min(box.xmin, b.xmin), std::min(box.ymin, b.ymin), std::max(box.xmax, b.xmax),
             std::max(box.ymax, b.ymax)};
    }
    const double diagonal = std::hypot(box.xmax - box.xmin, box.ymax - box.ymin);
    if (!(diagonal >= kMinBoundingBoxExtent))
      throw_input_error(
          source, "object is too small: its bounding-box diagonal is " + round_trip_number(diagonal) + ", below the limit 1e-9");
  }
  return total;
}

// The polygons without repeated consecutive vertices, exactly.
struct DistinctRings {
  std::vector<std::vector<Point2>> points;
  std::vector<std::vector<std::size_t>> original;  // file vertex number of each kept vertex
  std::size_t removed = 0;
  std::vector<std::size_t> repaired_polygons;

  // Edge j of a ring runs from its kept vertex j; its file number is that vertex's.
  [[nodiscard]] std::size_t edge_name(std::size_t polygon, std::size_t edge) const { return original[polygon][edge]; }
};

// Repeated consecutive vertices (cyclically): keep vertex j iff it differs from
// vertex j + 1. That keeps the last of every run, so the edge that leaves a kept
// vertex has the number of an edge of the file (edge j runs from vertex j to j + 1).
DistinctRings distinct_rings(const std::string& source, const std::vector<std::vector<Vec2>>& polygons) {
  DistinctRings r;
  auto& points = r.points;
  auto& original = r.original;
  points.resize(polygons.size());
  original.resize(polygons.size());
  for (std::size_t i = 0; i < polygons.size(); ++i) {
    const auto& polygon = polygons[i];
    const std::size_t n = polygon.size();
    for (std::size_t j = 0; j < n; ++j) {
      if (polygon[j] != polygon[(j + 1) % n]) {
        points[i].emplace_back(polygon[j].x(), polygon[j].y());
        original[i].push_back(j);
      }
    }
    if (points[i].size() < n) {
      r.removed += n - points[i].size();
      r.repaired_polygons.push_back(i);
    }
    if (points[i].size() < 3)
      throw_input_error(source, "polygon " + std::to_string(i) + " has only " + std::to_string(points[i].size()) +
                                    " distinct consecutive vertices; a polygon needs at least 3");
  }
  return r;
}

// Zero area: all vertices on one line (exact).
void check_nonzero_area(const std::string& source, const std::vector<std::vector<Point2>>& points) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    std::size_t k = 1;
    while (k < p.size() && p[k] == p[0]) ++k;
    bool flat = true;
    for (std::size_t j = k + 1; j < p.size() && flat; ++j)
      flat = CGAL::orientation(p[0], p[k], p[j]) == CGAL::COLLINEAR;
    if (flat)
      throw_input_error(source, "polygon " + std::to_string(i) + " has zero area (all its vertices are collinear)");
  }
}

// Adjacent edges may only share their common vertex: the boundary must not double back.
void check_no_doubling_back(const std::string& source, const DistinctRings& r) {
  const auto& points = r.points;
  const auto& original = r.original;
  auto edge_name = [&](std::size_t polygon, std::size_t edge) { return r.edge_name(polygon, edge); };
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    const std::size_t n = p.size();
    for (std::size_t j = 0; j < n; ++j) {
      const Point2& a = p[(j + n - 1) % n];
      const Point2& b = p[j];
      const Point2& c = p[(j + 1) % n];
      if (CGAL::orientation(a, b, c) == CGAL::COLLINEAR && CGAL::angle(a, b, c) == CGAL::ACUTE)
        throw_input_error(
            source, "polygon " + std::to_string(i) + " is self-intersecting: edges " +
                        std::to_string(edge_name(i, (j + n - 1) % n)) + " and " + std::to_string(edge_name(i, j)) +
                        " overlap (the boundary doubles back at vertex " + std::to_string(original[i][j]) + ")");
    }
  }
}

// How the boundaries of the polygons meet, once no polygon meets itself.
struct Contacts {
  bool crossing = false;  ///< two polygons cross (pieces of one object, to be united)
  std::set<std::pair<std::size_t, std::size_t>> meeting;  ///< polygon pairs (i < j) whose boundaries meet
  std::string first;      ///< the first crossing, for messages: "edge 1 of polygon 0 and edge 3 of polygon 2 cross"
  std::pair<std::size_t, std::size_t> first_pair{0, 0};
};

// Non-adjacent edges (in one polygon or in two) must not meet at all: box
// filter + exact test. Crossings between simple polygons are allowed (the
// pieces of one object, to be united); touching is refused.
Contacts check_edges_disjoint(const std::string& source, const DistinctRings& r, std::size_t total) {
  const auto& points = r.points;
  const auto& original = r.original;
  auto edge_name = [&](std::size_t polygon, std::size_t edge) { return r.edge_name(polygon, edge); };
  std::vector<EdgeRef> edges;
  edges.reserve(total);
  using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 2, std::size_t>;
  std::vector<Box> boxes;
  boxes.reserve(total);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::size_t n = points[i].size();
    for (std::size_t j = 0; j < n; ++j) {
      const Point2& a = points[i][j];
      const Point2& b = points[i][(j + 1) % n];
      boxes.emplace_back((a.bbox() + b.bbox()), edges.size());
      edges.push_back({i, j});
    }
  }
  auto segment = [&](const EdgeRef& e) {
    const auto& p = points[e.polygon];
    return Segment2(p[e.edge], p[(e.edge + 1) % p.size()]);
  };
  // The smallest intersecting pairs (by edge id, for deterministic messages):
  // within one polygon (always an error) and between two; and every pair of
  // polygons that meet (a polygon meeting another is never its hole).
  constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  std::pair<std::size_t, std::size_t> worst_self{kNone, 0}, worst_between{kNone, 0};
  Contacts contacts;
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), [&](const Box& x, const Box& y) {
    std::size_t u = x.info();
    std::size_t v = y.info();
    if (u > v) std::swap(u, v);
    const EdgeRef& eu = edges[u];
    const EdgeRef& ev = edges[v];
    if (eu.polygon == ev.polygon) {
      const std::size_t n = points[eu.polygon].size();
      if (ev.edge == eu.edge + 1 || (eu.edge == 0 && ev.edge == n - 1)) return;  // adjacent: checked above
    }
    auto& worst = eu.polygon == ev.polygon ? worst_self : worst_between;
    const auto pair = std::minmax(eu.polygon, ev.polygon);
    const bool known_pair = eu.polygon == ev.polygon || contacts.meeting.count(pair) > 0;
    if (std::make_pair(u, v) >= worst && known_pair) return;
    if (!CGAL::do_intersect(segment(eu), segment(ev))) return;
    if (eu.polygon != ev.polygon) contacts.meeting.insert(pair);
    if (std::make_pair(u, v) < worst) worst = {u, v};
  });
  const bool self_crossing = worst_self.first != kNone;
  if (!self_crossing && worst_between.first == kNone) return contacts;
  const auto worst = self_crossing ? worst_self : worst_between;
  const EdgeRef& a = edges[worst.first];
  const EdgeRef& b = edges[worst.second];
  const std::string kind = contact_kind(segment(a), segment(b));
  // Pieces that only touch would make a pinched outline: refused below.
  if (!self_crossing && kind != "touch") {
    contacts.crossing = true;
    contacts.first_pair = {a.polygon, b.polygon};
    contacts.first = "edge " + std::to_string(edge_name(a.polygon, a.edge)) + " of polygon " +
                     std::to_string(a.polygon) + " and edge " + std::to_string(edge_name(b.polygon, b.edge)) +
                     " of polygon " + std::to_string(b.polygon) + " " + kind;
    return contacts;
  }
  const std::size_t na = points[a.polygon].size();
  const std::size_t nb = points[b.polygon].size();
  if (a.polygon == b.polygon) {
    throw_input_error(source, "polygon " + std::to_string(a.polygon) + " is self-intersecting: edges " +
                                  std::to_string(edge_name(a.polygon, a.edge)) + " and " +
                                  std::to_string(edge_name(b.polygon, b.edge)) + " " + kind + " (edge " +
                                  std::to_string(edge_name(a.polygon, a.edge)) + " runs from vertex " +
                                  std::to_string(original[a.polygon][a.edge]) + " to vertex " +
                                  std::to_string(original[a.polygon][(a.edge + 1) % na]) + ", edge " +
                                  std::to_string(edge_name(b.polygon, b.edge)) + " from vertex " +
                                  std::to_string(original[b.polygon][b.edge]) + " to vertex " +
                                  std::to_string(original[b.polygon][(b.edge + 1) % nb]) + ")");
  }
  throw_input_error(source, "polygons " + std::to_string(a.polygon) + " and " + std::to_string(b.polygon) +
                                " intersect: edge " + std::to_string(edge_name(a.polygon, a.edge)) + " of polygon " +
                                std::to_string(a.polygon) + " and edge " +
                                std::to_string(edge_name(b.polygon, b.edge)) + " of polygon " +
                                std::to_string(b.polygon) + " " + kind);
}

// Crossing polygons are pieces to unite; with polygons inside others (holes)
// in the same file that would be ambiguous (a crossing hole, two overlapping
// holes, or a piece swallowing a hole): refused, naming both.
void refuse_crossing_with_holes(const std::string& source, const Contacts& contacts,
                                const internal::RingNesting& nesting) {
  std::size_t inner = 0;
  while (nesting.level[inner] == 0) ++inner;
  const auto [a, b] = contacts.first_pair;
  const int pa = nesting.parent[a], pb = nesting.parent[b];
  if (pa >= 0 && pa == pb)
    throw_input_error(source, "polygons " + std::to_string(a) + " and " + std::to_string(b) + ", holes of polygon " +
                                  std::to_string(pa) + ", overlap: " + contacts.first +
                                  " (holes must be disjoint; an island in a hole lies strictly inside it)");
  throw_input_error(source, "polygons " + std::to_string(a) + " and " + std::to_string(b) + " cross (" +
                                contacts.first + ") and polygon " + std::to_string(inner) + " lies inside polygon " +
                                std::to_string(nesting.parent[inner]) +
                                ": in a file with holes polygons must not cross (a hole lies strictly inside its "
                                "outer boundary)");
}

// Orientation: each polygon counter-clockwise, from its distinct vertices,
// into polygons; returns the ones reversed. At the lowest-leftmost vertex the
// turn is strict for a simple polygon, so its exact orientation decides.
std::vector<std::size_t> orient_counter_clockwise(const std::vector<std::vector<Point2>>& points,
                                                  std::vector<std::vector<Vec2>>& polygons) {
  std::vector<std::size_t> reversed;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    const std::size_t n = p.size();
    std::size_t low = 0;
    for (std::size_t j = 1; j < n; ++j)
      if (p[j].y() < p[low].y() || (p[j].y() == p[low].y() && p[j].x() < p[low].x())) low = j;
    const bool clockwise = CGAL::orientation(p[(low + n - 1) % n], p[low], p[(low + 1) % n]) == CGAL::CLOCKWISE;
    std::vector<Vec2> out;
    out.reserve(n);
    for (const auto& q : p) out.emplace_back(q.x(), q.y());
    if (clockwise) {
      std::reverse(out.begin(), out.end());
      reversed.push_back(i);
    }
    polygons[i] = std::move(out);
  }
  return reversed;
}


void validate_rings(Object& object, bool united);

// The object's polygons cross one another (each is simple): the object is
// their exact union, validated again (rounding the crossings to doubles could
// make new contacts, which are then refused as usual). The holes the union
// encloses are holes of the object.
void unite_overlapping_polygons(Object& object) {
  const std::size_t pieces = object.polygons.size();
  std::size_t vertices = 0;
  for (const auto& p : object.polygons) vertices += p.size();
  const auto united = internal::union_of_polygons(object.polygons);
  std::vector<std::string> notes = std::move(object.notes);
  object.polygons = united.outlines;
  object.polygons.insert(object.polygons.end(), united.holes.begin(), united.holes.end());
  object.nested.clear();
  object.notes.clear();
  validate_rings(object, /*united=*/true);
  const std::size_t outlines = object.polygons.size();
  const auto holes = static_cast<std::size_t>(std::count_if(object.nested.begin(), object.nested.end(),
                                                            [](const NestedRing& r) { return r.level % 2 == 1; }));
  std::string what = std::to_string(outlines) + (outlines == 1 ? " polygon" : " polygons");
  if (holes > 0) what += " with " + std::to_string(holes) + (holes == 1 ? " hole" : " holes");
  notes.push_back("the " + std::to_string(pieces) + " polygons (" + std::to_string(vertices) +
                  " vertices) overlap: the object is their exact union (" + what + ", " +
                  std::to_string(object.vertex_count()) + " vertices)");
  for (auto& n : object.notes) notes.push_back(std::move(n));
  object.notes = std::move(notes);
}

// One validation pass over every ring of the object (outlines and nested
// rings, which go back into one list): values, simple rings, contacts, then
// the union of crossing pieces or the nesting levels. `united`: the rings are
// a union's, not the file's polygons.
void validate_rings(Object& object, bool united) {
  const std::string& source = object.source;
  if (object.dimension != 2) throw_input_error(source, "expected a 2D object");
  auto& polygons = object.polygons;
  for (auto& ring : object.nested) polygons.push_back(std::move(ring.points));
  object.nested.clear();
  if (polygons.empty()) throw_input_error(source, "no polygons");
  const std::size_t total = check_polygon_values(source, polygons);
  const DistinctRings rings = distinct_rings(source, polygons);
  check_nonzero_area(source, rings.points);
  check_no_doubling_back(source, rings);
  const Contacts contacts = check_edges_disjoint(source, rings, total);
  auto distinct_polygons = [&] {
    for (std::size_t i = 0; i < polygons.size(); ++i) {
      polygons[i].clear();
      for (const auto& q : rings.points[i]) polygons[i].emplace_back(q.x(), q.y());
    }
  };
  if (contacts.crossing) {
    distinct_polygons();
    if (const auto nesting = internal::nest_rings(polygons, contacts.meeting); nesting.any_nested())
      refuse_crossing_with_holes(source, contacts, nesting);
    if (united)  // a second union could swallow a hole: refuse instead
      throw_input_error(source, "the union of the overlapping polygons crosses itself once rounded to doubles (" +
                                    contacts.first + ")");
    unite_overlapping_polygons(object);
    return;
  }
  const std::vector<std::size_t> reversed = orient_counter_clockwise(rings.points, polygons);
  const internal::RingNesting nesting = internal::nest_rings(polygons);
  const std::string nesting_note = internal::assign_rings_by_level(object, std::move(polygons), nesting, !united);
  const std::size_t removed = rings.removed;
  const auto& repaired_polygons = rings.repaired_polygons;
  if (removed > 0)
    object.notes.push_back("removed " + std::to_string(removed) + " repeated consecutive " +
                           (removed == 1 ? "vertex" : "vertices") + " (polygon" +
                           (repaired_polygons.size() == 1 ? " " : "s ") + list_numbers(repaired_polygons) + ")");
  // Orientation is normalised per level; only outlines given clockwise get a note (as before holes existed).
  std::vector<std::size_t> reversed_outlines;
  for (std::size_t i : reversed)
    if (nesting.level[i] == 0) reversed_outlines.push_back(i);
  if (!reversed_outlines.empty())
    object.notes.push_back("reversed " + std::to_string(reversed_outlines.size()) + " clockwise polygon" +
                           (reversed_outlines.size() == 1 ? "" : "s") + " to counter-clockwise (polygon" +
                           (reversed_outlines.size() == 1 ? " " : "s ") + list_numbers(reversed_outlines) + ")");
  if (!nesting_note.empty()) object.notes.push_back(nesting_note);
}

}  // namespace

void validate_polygons(Object& object) { validate_rings(object, /*united=*/false); }

}  // namespace caging

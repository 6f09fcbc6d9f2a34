// Golden results on the canonical objects (scenes/objects/): every fast
// setting is recomputed and compared with tests/golden/*.json, so a change
// anywhere in the pipeline (decomposition, roadmaps, solver, report order)
// that moves a number shows up as a readable diff. Regenerate on purpose with
// scripts/regen-golden.sh (tests/golden/README.md).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numeric>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "caging/roadmaps/two_finger.h"
#include "caging/solvers/dispersion.h"
#include "caging/roadmaps/n_finger_caging.h"
#include "caging/io/scene.h"

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using caging::CageMode;
using caging::CageResult;
using caging::Placement;

// Tolerances: relative on values, relative to the object's size on coordinates.
constexpr double kValueTolerance = 1e-7;
constexpr double kCoordinateTolerance = 1e-6;

/// One setting of `caging cages` on one canonical object.
struct Setting {
  std::string object;  ///< file name in scenes/objects/
  int fingers = 2;
  std::string dispersion = "distance";
  std::vector<caging::DistanceConstraint> constraints;  ///< 0-based fingers
  caging::DispersionParams params;                      ///< lattice only
  std::string variant;  ///< tells apart settings the stem would not ("ring": lattice edges on a ring)

  /// "star.json 3 fingers adj2 maxdist 1 2 1.5": how diffs name it.
  [[nodiscard]] std::string label() const {
    std::ostringstream s;
    s << object << " " << fingers << " fingers " << dispersion;
    if (dispersion == "lattice") {
      s << " p=" << (std::isinf(params.p) ? std::string("inf") : number(params.p));
      for (const auto& e : params.edges) s << " " << e.i + 1 << "-" << e.j + 1 << ":" << number(e.weight);
    }
    for (const auto& c : constraints) s << " maxdist " << c.i + 1 << " " << c.j + 1 << " " << number(c.distance);
    return s.str();
  }
  /// The golden file's stem: "star.3f-adj2-maxdist12".
  [[nodiscard]] std::string file_stem() const {
    std::string s = object.substr(0, object.rfind('.')) + "." + std::to_string(fingers) + "f-" + dispersion;
    if (dispersion == "lattice") s += std::isinf(params.p) ? "-pinf" : "-p" + number(params.p);
    for (const auto& c : constraints) s += "-maxdist" + std::to_string(c.i + 1) + std::to_string(c.j + 1);
    if (!variant.empty()) s += "-" + variant;
    return s;
  }
  static std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
  }
};

void PrintTo(const Setting& s, std::ostream* os) { *os << s.label(); }

Setting two_finger(const std::string& object) { return {object, 2, "distance", {}, {}, {}}; }
Setting n_finger(const std::string& object, int fingers, const std::string& dispersion,
                 std::vector<caging::DistanceConstraint> constraints = {}) {
  return {object, fingers, dispersion, std::move(constraints), {}, {}};
}
Setting lattice(const std::string& object, double p) {
  Setting s{object, 3, "lattice", {}, {}, {}};
  s.params.p = p;
  s.params.edges = {{0, 1, 1.0}, {1, 2, 2.0}};  // a weighted chain 1-2-3 (not a ring)
  return s;
}
// The chain closed by 3-1 (weight 1): on the convex polygon the chain has no
// cage (finger 1 and 3 are not held together), the ring has.
Setting lattice_ring(const std::string& object, double p) {
  Setting s = lattice(object, p);
  s.params.edges.push_back({2, 0, 1.0});
  s.variant = "ring";
  return s;
}

// The settings that run fast (all together in a few seconds on a 2-core
// box). The slow ones are listed in tests/golden/README.md.
std::vector<Setting> settings() {
  std::vector<Setting> out;
  for (const char* object : {"star.json", "phone.json", "jigsaw.json", "snake.json", "gun.json", "maze.json",
                             "convex_polygon.json", "saw_k3.json", "saw_k4.json", "saw_k6.json", "hexagon.off",
                             "culled.off", "crate.off", "convex_polyhedron.off"})
    out.push_back(two_finger(object));
  for (const char* object : {"star.json", "phone.json", "jigsaw.json", "snake.json", "gun.json", "maze.json",
                             "convex_polygon.json", "saw_k3.json", "saw_k4.json", "saw_k6.json"})
    out.push_back(n_finger(object, 3, "adj2"));
  out.push_back(n_finger("convex_polygon.json", 4, "adj2"));
  out.push_back(n_finger("convex_polygon.json", 3, "adj2", {{0, 1, 4.0}}));
  out.push_back(n_finger("convex_polygon.json", 3, "maxpair"));
  out.push_back(n_finger("convex_polygon.json", 3, "adjmax"));
  out.push_back(n_finger("convex_polygon.json", 3, "ring1"));
  out.push_back(lattice("convex_polygon.json", 2.0));
  out.push_back(lattice_ring("convex_polygon.json", 2.0));
  out.push_back(lattice("star.json", 2.0));
  out.push_back(n_finger("star.json", 3, "adj2", {{0, 2, 3.0}}));
  // 3D n-finger on the overlapping cover (fast since the cover: 8 cells).
  out.push_back(n_finger("convex_polyhedron.off", 4, "adj2"));
  out.push_back(n_finger("convex_polyhedron.off", 5, "adj2"));
  return out;
}

// --- computing a setting, as `caging cages` does ------------------------------

struct Computed {
  CageResult result;
  double size = 1.0;  ///< the object's bounding-box diagonal (coordinate tolerance scale)
};

double object_size(const caging::Object& object) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  auto add = [&](const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const auto& polygon : object.polygons)
    for (const auto& p : polygon) add({p.x(), p.y(), 0.0});
  for (const auto& p : object.mesh.vertices) add(p);
  return (hi - lo).norm();
}

// merge_cells = false squeezes on the triangulation: a different
// decomposition of the same free space, used to tell ambiguous
// representatives (ties) from unique ones when regenerating.
Computed compute(const Setting& s, bool merge_cells = true) {
  const caging::Scene scene = caging::load_scene(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/" + s.object);
  Computed out;
  out.size = object_size(scene.object);
  caging::DecompositionOptions decomposition;
  decomposition.merge_cells = merge_cells;
  if (s.fingers == 2 && s.dispersion == "distance" && s.constraints.empty()) {
    caging::CageOptions options;
    options.decomposition = decomposition;
    out.result = caging::TwoFingerCaging(scene.object, options).result();
    return out;
  }
  caging::NFingerOptions n;
  n.fingers = s.fingers;
  n.dispersion = s.dispersion;
  n.dispersion_params = s.params;
  n.max_distances = s.constraints;
  n.decomposition = decomposition;
  const caging::NFingerCaging caging(scene.object, n);
  out.result = caging.result();
  return out;
}

// Finger permutations that map the setting onto itself (the same cage).
std::vector<std::vector<int>> symmetries(const Setting& s) {
  const auto dispersion = caging::make_dispersion(s.dispersion, s.fingers, s.params);
  auto normalized = [](std::vector<std::tuple<int, int, double>> v) {
    for (auto& [i, j, d] : v)
      if (i > j) std::swap(i, j);
    std::sort(v.begin(), v.end());
    return v;
  };
  std::vector<std::tuple<int, int, double>> base;
  for (const auto& c : s.constraints) base.emplace_back(c.i, c.j, c.distance);
  base = normalized(base);
  std::vector<std::vector<int>> out;
  for (const auto& p : dispersion->symmetries()) {
    std::vector<std::tuple<int, int, double>> mapped;
    for (const auto& c : s.constraints) mapped.emplace_back(p[c.i], p[c.j], c.distance);
    if (normalized(mapped) == base) out.push_back(p);
  }
  return out;
}

// Largest finger distance between two placements, under the best symmetry.
double placement_distance(const Placement& a, const std::vector<std::vector<double>>& b,
                          const std::vector<std::vector<int>>& group) {
  double best = 1e300;
  for (const auto& p : group) {
    double worst = 0.0;
    for (std::size_t f = 0; f < a.size(); ++f) {
      const auto& q = b[static_cast<std::size_t>(p[f])];
      double d2 = 0.0;
      for (int k = 0; k < a[f].size(); ++k) d2 += std::pow(a[f](k) - q[static_cast<std::size_t>(k)], 2);
      worst = std::max(worst, std::sqrt(d2));
    }
    best = std::min(best, worst);
  }
  return best;
}

std::vector<std::vector<double>> to_vectors(const Placement& p) {
  std::vector<std::vector<double>> out;
  for (const auto& x : p) out.emplace_back(x.data(), x.data() + x.size());
  return out;
}

// --- golden files ---------------------------------------------------------------

fs::path golden_path(const Setting& s) {
  return fs::path(CAGING_SOURCE_DIR) / "tests" / "golden" / (s.file_stem() + ".json");
}

bool same_value(double a, double b) { return std::abs(a - b) <= kValueTolerance * std::max(std::abs(a), std::abs(b)) + 1e-12; }

Json to_golden(const Setting& s, const Computed& c, const Computed* alternative) {
  const auto group = symmetries(s);
  Json j;
  j["setting"] = s.label();
  j["object"] = s.object;
  j["fingers"] = s.fingers;
  j["dispersion"] = c.result.dispersion;
  int squeeze = 0, stretch = 0;
  for (const auto& set : c.result.solution_sets) (set.mode == CageMode::kSqueeze ? squeeze : stretch)++;
  j["squeeze_sets"] = squeeze;
  j["stretch_sets"] = stretch;
  Json sets = Json::array();
  for (const auto& set : c.result.solution_sets) {
    Json e;
    e["id"] = set.id;
    e["mode"] = caging::to_string(set.mode);
    e["critical_value"] = set.critical_value;
    e["representative_dispersion"] = set.representative_dispersion;
    e["quality"] = set.quality;
    Json rep = Json::array();
    for (const auto& x : to_vectors(set.representative)) rep.push_back(x);
    e["representative"] = rep;
    // Unique when the other decomposition puts the representative at the
    // same place; otherwise (a tie, or a minimizer that is not unique) only
    // its dispersion is compared.
    bool ambiguous = true;
    if (alternative) {
      for (const auto& other : alternative->result.solution_sets)
        if (other.mode == set.mode && same_value(other.critical_value, set.critical_value) &&
            same_value(other.representative_dispersion, set.representative_dispersion) &&
            placement_distance(other.representative, to_vectors(set.representative), group) <=
                kCoordinateTolerance * c.size)
          ambiguous = false;
    }
    e["representative_ambiguous"] = ambiguous;
    sets.push_back(e);
  }
  j["solution_sets"] = sets;
  return j;
}

std::string rel_text(double a, double b) {
  char buf[64];
  const double scale = std::max(std::abs(a), std::abs(b));
  std::snprintf(buf, sizeof buf, "rel %.1e", scale > 0 ? std::abs(a - b) / scale : 0.0);
  return buf;
}

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// Differences between a recomputed result and its golden file, one line each,
// naming the setting, the solution set and both numbers.
std::vector<std::string> compare(const Setting& s, const Computed& c, const Json& golden) {
  std::vector<std::string> diffs;
  const std::string who = s.label() + ": ";
  int squeeze = 0, stretch = 0;
  for (const auto& set : c.result.solution_sets) (set.mode == CageMode::kSqueeze ? squeeze : stretch)++;
  if (squeeze != golden["squeeze_sets"].get<int>() || stretch != golden["stretch_sets"].get<int>()) {
    diffs.push_back(who + std::to_string(squeeze) + " squeezing / " + std::to_string(stretch) +
                    " stretching solution sets != golden " + std::to_string(golden["squeeze_sets"].get<int>()) + " / " +
                    std::to_string(golden["stretch_sets"].get<int>()));
  }
  const auto group = symmetries(s);
  const auto& gold = golden["solution_sets"];
  const std::size_t common = std::min(gold.size(), c.result.solution_sets.size());
  // Differences of recomputed set k against golden set g (empty when they agree).
  auto differences = [&](std::size_t k, std::size_t g) {
    std::vector<std::string> out;
    const auto& set = c.result.solution_sets[k];
    const auto& e = gold[g];
    const std::string name = who + "set " + std::to_string(g) + " ";
    if (caging::to_string(set.mode) != e["mode"].get<std::string>())
      out.push_back(name + "mode " + caging::to_string(set.mode) + " != golden " + e["mode"].get<std::string>());
    const std::tuple<const char*, double, double> values[] = {
        {"critical value", set.critical_value, e["critical_value"].get<double>()},
        {"representative dispersion", set.representative_dispersion, e["representative_dispersion"].get<double>()},
        {"quality", set.quality, e["quality"].get<double>()}};
    for (const auto& [what, now, was] : values) {
      // Quality is a difference of two values: its tolerance is theirs.
      const double scale = std::string(what) == "quality"
                               ? std::max({std::abs(set.critical_value), std::abs(was), std::abs(now)})
                               : std::max(std::abs(now), std::abs(was));
      if (std::abs(now - was) > kValueTolerance * scale + 1e-12)
        out.push_back(name + what + " " + num(now) + " != golden " + num(was) + " (" + rel_text(now, was) + ")");
    }
    std::vector<std::vector<double>> rep;
    for (const auto& x : e["representative"]) rep.push_back(x.get<std::vector<double>>());
    if (!e["representative_ambiguous"].get<bool>()) {
      const double d = placement_distance(set.representative, rep, group);
      if (!(d <= kCoordinateTolerance * c.size)) {
        std::ostringstream line;
        line << name << "representative moved by " << num(d) << " (object size " << num(c.size)
             << "; tolerance " << kCoordinateTolerance << " x size): now " << Json(to_vectors(set.representative)).dump()
             << ", golden " << e["representative"].dump();
        out.push_back(line.str());
      }
    }
    return out;
  };
  // Sets are compared in report order; sets of equal quality and critical
  // value may come in either order (their tie-break is a roadmap index, which
  // depends on the decomposition), so a set that differs from the golden one
  // at its index may match another golden set of the same values.
  std::vector<char> used(gold.size(), 0);
  std::vector<std::size_t> unmatched;
  for (std::size_t k = 0; k < common; ++k) {
    if (differences(k, k).empty() && !used[k]) {
      used[k] = 1;
      continue;
    }
    unmatched.push_back(k);
  }
  for (std::size_t k : unmatched) {
    bool found = false;
    for (std::size_t g = 0; g < gold.size() && !found; ++g)
      if (!used[g] && differences(k, g).empty()) used[g] = 1, found = true;
    if (!found)
      for (const auto& line : differences(k, k)) diffs.push_back(line);
  }
  for (std::size_t k = common; k < c.result.solution_sets.size(); ++k)
    diffs.push_back(who + "set " + std::to_string(k) + " is new (critical value " +
                    num(c.result.solution_sets[k].critical_value) + ")");
  for (std::size_t g = common; g < gold.size(); ++g)
    diffs.push_back(who + "golden set " + std::to_string(g) + " (critical value " +
                    num(gold[g]["critical_value"].get<double>()) + ") is missing");
  return diffs;
}

// The representative is a placement of the set's representative dispersion,
// whether or not it is unique: checked on every run.
std::vector<std::string> check_representatives(const Setting& s, const Computed& c) {
  std::vector<std::string> out;
  const auto dispersion = caging::make_dispersion(s.dispersion, s.fingers, s.params);
  for (const auto& set : c.result.solution_sets) {
    Eigen::MatrixXd x(c.result.dimension, s.fingers);
    for (int f = 0; f < s.fingers; ++f) x.col(f) = set.representative[static_cast<std::size_t>(f)];
    const double v = dispersion->value(x);
    // Coordinates are good to about 1e-9 of the size; the value to that much.
    const double tol = 1e-7 * std::max(std::abs(v), std::pow(c.size, dispersion->scaling_degree()));
    if (!(std::abs(v - set.representative_dispersion) <= tol))
      out.push_back(s.label() + ": set " + std::to_string(set.id) + " representative has dispersion " + num(v) +
                    " != its reported " + num(set.representative_dispersion));
  }
  return out;
}

// Two-space indented JSON with every innermost array of numbers (a point)
// on one line: one line per number would make the files five times longer.
std::string compact_points(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '[') {
      const std::size_t close = text.find(']', i);
      if (close != std::string::npos && text.substr(i + 1, close - i - 1).find_first_of("[{\"") == std::string::npos) {
        std::istringstream words(text.substr(i + 1, close - i - 1));
        std::string flat = "[", word;
        while (words >> word) flat += (flat.size() > 1 ? " " : "") + word;
        out += flat + "]";
        i = close;
        continue;
      }
    }
    out += text[i];
  }
  return out;
}

bool regenerating() {
  const char* v = std::getenv("CAGING_REGENERATE_GOLDEN");
  return v && std::string(v) == "1";
}

class Golden : public ::testing::TestWithParam<Setting> {};

TEST_P(Golden, MatchesTheGoldenFile) {
  const Setting& s = GetParam();
  const Computed c = compute(s);
  for (const auto& line : check_representatives(s, c)) ADD_FAILURE() << line;
  const fs::path path = golden_path(s);
  if (regenerating()) {
    const Computed alternative = compute(s, /*merge_cells=*/false);
    std::ofstream(path, std::ios::binary) << compact_points(to_golden(s, c, &alternative).dump(2)) << "\n";
    std::printf("wrote %s\n", path.string().c_str());
    return;
  }
  std::ifstream in(path, std::ios::binary);
  ASSERT_TRUE(in) << s.label() << ": no golden file " << path << " (run scripts/regen-golden.sh)";
  const Json golden = Json::parse(in);
  const auto diffs = compare(s, c, golden);
  std::string text;
  for (const auto& line : diffs) text += line + "\n";
  EXPECT_TRUE(diffs.empty()) << text << "(if the change is intended: scripts/regen-golden.sh, see tests/golden/README.md)";
}

std::string test_name(const ::testing::TestParamInfo<Setting>& info) {
  std::string name = info.param.file_stem();
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(CanonicalObjects, Golden, ::testing::ValuesIn(settings()), test_name);

// The comparison itself: a 1 % change of a critical value is reported with
// the setting, the set and both numbers.
TEST(GoldenCompare, ReportsAOnePercentChange) {
  const Setting s = n_finger("convex_polygon.json", 3, "adj2");
  Computed c = compute(s);
  ASSERT_FALSE(c.result.solution_sets.empty());
  const Json golden = to_golden(s, c, nullptr);
  EXPECT_TRUE(compare(s, c, golden).empty());
  c.result.solution_sets[0].critical_value *= 1.01;
  const auto diffs = compare(s, c, golden);
  ASSERT_FALSE(diffs.empty());
  EXPECT_NE(diffs[0].find("convex_polygon.json 3 fingers adj2: set 0 critical value"), std::string::npos) << diffs[0];
  EXPECT_NE(diffs[0].find("!= golden"), std::string::npos) << diffs[0];
  EXPECT_NE(diffs[0].find("rel 9.9e-03"), std::string::npos) << diffs[0];
}

// The comparison catches a representative that moved while every number
// stayed: compared with its own computation, every representative is unique
// (not ambiguous), so its coordinates are compared.
TEST(GoldenCompare, ReportsAMovedRepresentative) {
  const Setting s = n_finger("convex_polygon.json", 3, "adj2");
  const Computed c = compute(s);
  ASSERT_FALSE(c.result.solution_sets.empty());
  const Json golden = to_golden(s, c, &c);
  ASSERT_FALSE(golden["solution_sets"][0]["representative_ambiguous"].get<bool>());
  EXPECT_TRUE(compare(s, c, golden).empty());
  Computed moved = c;
  moved.result.solution_sets[0].representative[1](0) += 1e-4 * c.size;  // 100 times the tolerance
  const auto diffs = compare(s, moved, golden);
  ASSERT_EQ(diffs.size(), 1u);
  EXPECT_NE(diffs[0].find("convex_polygon.json 3 fingers adj2: set 0 representative moved by "), std::string::npos)
      << diffs[0];
  EXPECT_NE(diffs[0].find("(object size " + num(c.size)), std::string::npos) << diffs[0];
  // A tenth of the tolerance is no difference.
  moved = c;
  moved.result.solution_sets[0].representative[1](0) += 1e-7 * c.size;
  EXPECT_TRUE(compare(s, moved, golden).empty());
}

}  // namespace

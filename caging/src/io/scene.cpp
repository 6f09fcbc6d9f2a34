#include "caging/io/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "caging/support/error.h"
#include "caging/geometry/loaders.h"
#include "caging/geometry/pieces.h"
#include "io/parse_number.h"

namespace caging {

bool is_scene_file(const std::string& path) {
  if (std::filesystem::path(path).extension() != ".json") return false;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;  // load_object then says what is wrong
  const auto j = nlohmann::json::parse(read_input_file(path), nullptr, /*allow_exceptions=*/false);
  return j.is_object() && j.contains("object");
}

namespace {

/// " (line L, column C)" of the first `"key":` in a JSON text, or "" when the key
/// is written with escapes (nlohmann::json keeps no positions after parsing).
std::string key_position(const std::string& text, const std::string& key) {
  const std::string quoted = "\"" + key + "\"";
  for (std::size_t at = text.find(quoted); at != std::string::npos; at = text.find(quoted, at + 1)) {
    std::size_t k = at + quoted.size();
    while (k < text.size() && (text[k] == ' ' || text[k] == '\t' || text[k] == '\r' || text[k] == '\n')) ++k;
    if (k == text.size() || text[k] != ':') continue;
    const std::size_t line_start = text.rfind('\n', at);
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n');
    const std::size_t column = line_start == std::string::npos ? at + 1 : at - line_start;
    return " (line " + std::to_string(line) + ", column " + std::to_string(column) + ")";
  }
  return "";
}


// Where a scene's object comes from, relative to the scene's folder: one
// file, pieces (their union), shape bounds, or a body of a MuJoCo model.
struct SceneObjectSource {
  std::string inner_path, outer_path;     // shape bounds
  std::vector<std::string> piece_paths;   // an object given as pieces
  std::string model_path, model_body;     // a MuJoCo body
};

// The scene's "object": a file name, a list of them, {"inner": FILE, "outer":
// FILE} or {"model": FILE, "body": NAME}.
void read_scene_object(const std::string& path, const nlohmann::json& v, Scene& scene, SceneObjectSource& source) {
  const auto base = std::filesystem::path(path).parent_path();
  auto relative = [&](const nlohmann::json& f) { return (base / f.get<std::string>()).lexically_normal().string(); };
  if (v.is_object() && (v.contains("model") || v.contains("body"))) {
    for (auto b = v.begin(); b != v.end(); ++b)
      if (b.key() != "model" && b.key() != "body")
        throw_input_error(path, "key 'object': unknown key '" + b.key() + "' (expected \"model\" and \"body\")");
    if (!v.contains("model") || !v["model"].is_string() || v["model"].get<std::string>().empty() ||
        !v.contains("body") || !v["body"].is_string() || v["body"].get<std::string>().empty())
      throw_input_error(path, "key 'object': a MuJoCo body needs a file name \"model\" and a name \"body\"");
    source.model_path = relative(v["model"]);
    source.model_body = v["body"].get<std::string>();
    scene.object_path = source.model_path + "#" + source.model_body;
  } else if (v.is_object()) {
    for (auto b = v.begin(); b != v.end(); ++b)
      if (b.key() != "inner" && b.key() != "outer")
        throw_input_error(path, "key 'object': unknown key '" + b.key() + "' (expected \"inner\" and \"outer\")");
    if (!v.contains("inner") || !v["inner"].is_string() || !v.contains("outer") || !v["outer"].is_string())
      throw_input_error(path, "key 'object': shape bounds need file names \"inner\" and \"outer\"");
    source.inner_path = relative(v["inner"]);
    source.outer_path = relative(v["outer"]);
    scene.object_path = source.inner_path;
  } else if (v.is_string()) {
    scene.object_path = relative(v);
  } else if (v.is_array() && !v.empty() &&
             std::all_of(v.begin(), v.end(), [](const auto& f) { return f.is_string(); })) {
    source.piece_paths.clear();
    for (const auto& f : v) source.piece_paths.push_back(relative(f));
    scene.object_path = join_pieces(source.piece_paths);
  } else {
    throw_input_error(path, "key 'object': expected a file name, a list of file names (the pieces of one "
                            "object), {\"inner\": FILE, \"outer\": FILE} or {\"model\": FILE, \"body\": NAME}");
  }
}

// The scene's "formation": [[x, y], ...], every finger with as many finite coordinates (2 or 3).
void read_scene_formation_points(const std::string& path, const nlohmann::json& v, SceneFormation& formation) {
  const std::string expected = "key 'formation': expected a list of at least 2 fingers [[x, y], ...] or [[x, y, z], ...]";
  if (!v.is_array() || v.size() < 2) throw_input_error(path, expected);
  for (std::size_t k = 0; k < v.size(); ++k) {
    const auto& f = v[k];
    const std::string where = "key 'formation': finger " + std::to_string(k + 1);
    if (!f.is_array() || f.size() < 2 || f.size() > 3) throw_input_error(path, where + ": expected [x, y] or [x, y, z]");
    if (f.size() != v[0].size())
      throw_input_error(path, where + ": " + std::to_string(f.size()) + " coordinates, finger 1 has " +
                                  std::to_string(v[0].size()));
    auto& point = formation.points.emplace_back();
    for (const auto& c : f) {
      if (!c.is_number() || !std::isfinite(c.get<double>())) throw_input_error(path, where + ": not a finite number");
      point.push_back(c.get<double>());
    }
  }
}

// The scene's "robust": {"p": ..., "m": ..., "M": ...}; the values are checked by the command.
void read_scene_robust(const std::string& path, const nlohmann::json& v, SceneFormation& formation) {
  if (!v.is_object()) throw_input_error(path, "key 'robust': expected {\"p\": ..., \"m\": ..., \"M\": ..., \"axis\": ...}");
  for (auto r = v.begin(); r != v.end(); ++r) {
    const auto& x = r.value();
    if (r.key() == "p") {
      if (x.is_string() && (x == "1" || x == "2" || x == "inf")) formation.p = x.get<std::string>();
      else if (x.is_number_integer() && (x == 1 || x == 2)) formation.p = std::to_string(x.get<std::int64_t>());
      else throw_input_error(path, "key 'robust.p': expected 1, 2 or \"inf\", got " + x.dump());
    } else if (r.key() == "m" || r.key() == "M") {
      if (!x.is_number_integer() || x.get<std::int64_t>() < 1 || x.get<std::int64_t>() > 100000 ||
          (x.is_number_unsigned() && x.get<std::uint64_t>() > 100000))
        throw_input_error(path, "key 'robust." + r.key() + "': expected an integer from 1 to 100000, got " + x.dump());
      (r.key() == "m" ? formation.m : formation.M) = static_cast<int>(x.get<std::int64_t>());
    } else if (r.key() == "axis") {
      if (x.is_string() && (x == "x" || x == "y" || x == "z")) {
        formation.axis = x.get<std::string>();
      } else if (x.is_array() && x.size() == 3 &&
                 std::all_of(x.begin(), x.end(), [](const auto& c) { return c.is_number() && std::isfinite(c.template get<double>()); })) {
        std::string text;
        for (const auto& c : x) {
          if (!text.empty()) text += ',';  // piece by piece: GCC 12 -Wrestrict
          text += c.dump();
        }
        formation.axis = text;
      } else {
        throw_input_error(path, "key 'robust.axis': expected \"x\", \"y\", \"z\" or [ax, ay, az], got " + x.dump());
      }
    } else {
      throw_input_error(path, "key 'robust': unknown key '" + r.key() + "' (expected \"p\", \"m\", \"M\" or \"axis\")");
    }
  }
}

// The scene's "combined": {"lambda": ..., "lower": ...}; the values are checked by the command.
void read_scene_combined(const std::string& path, const nlohmann::json& v, SceneFormation& formation) {
  if (!v.is_object()) throw_input_error(path, "key 'combined': expected {\"lambda\": ..., \"lower\": ...}");
  for (auto c = v.begin(); c != v.end(); ++c) {
    const auto& x = c.value();
    if (c.key() == "lambda") {
      if (!x.is_number() || !std::isfinite(x.get<double>()))
        throw_input_error(path, "key 'combined.lambda': expected a number in (0, 1), got " + x.dump());
      formation.lambda = x.get<double>();
    } else if (c.key() == "lower") {
      if (x.is_string() && x == "-inf") formation.lower = "-inf";
      else if (x.is_number() && std::isfinite(x.get<double>())) formation.lower = x.dump();
      else throw_input_error(path, "key 'combined.lower': expected a number or \"-inf\", got " + x.dump());
    } else {
      throw_input_error(path, "key 'combined': unknown key '" + c.key() + "' (expected \"lambda\" or \"lower\")");
    }
  }
}

// The scene's "dispersion": {"name": ..., "p": ..., "edges": [[i, j, weight], ...]}.
void read_scene_dispersion(const std::string& path, const nlohmann::json& v, Scene& scene) {
  if (!v.is_object() || !v.contains("name") || !v["name"].is_string())
    throw_input_error(path, "key 'dispersion': expected {\"name\": ...}");
  for (auto d = v.begin(); d != v.end(); ++d) {
    if (d.key() == "name") {
      scene.dispersion = d.value().get<std::string>();
    } else if (d.key() == "p") {
      if (d.value().is_string() && d.value() == "inf")
        scene.dispersion_params.p = std::numeric_limits<double>::infinity();
      else if (d.value().is_number()) scene.dispersion_params.p = d.value().get<double>();
      else throw_input_error(path, "key 'dispersion.p': expected 1, 2 or \"inf\"");
    } else if (d.key() == "edges") {
      if (!d.value().is_array()) throw_input_error(path, "key 'dispersion.edges': expected [[i, j, weight], ...]");
      for (std::size_t k = 0; k < d.value().size(); ++k) {
        const auto& e = d.value()[k];
        if (!e.is_array() || e.size() != 3 || !e[0].is_number_integer() || !e[1].is_number_integer() ||
            !e[2].is_number())
          throw_input_error(path, "key 'dispersion.edges' entry " + std::to_string(k) +
                                      ": expected [i, j, weight] with fingers numbered from 1");
        scene.dispersion_params.edges.push_back(
            {static_cast<int>(e[0].get<std::int64_t>()) - 1, static_cast<int>(e[1].get<std::int64_t>()) - 1,
             e[2].get<double>()});
      }
    } else {
      throw_input_error(path, "key 'dispersion': unknown key '" + d.key() + "'");
    }
  }
}

// One entry of the scene's "constraints", checked, in the text form
// parse_constraint reads (`where`: the entry, for messages). Appended piece
// by piece: " " + string here makes GCC 12 warn falsely (-Wrestrict).
std::string constraint_spec(const std::string& path, const nlohmann::json& c, const std::string& where) {
  if (!c.is_object()) throw_input_error(path, where + ": expected an object");
  for (auto f = c.begin(); f != c.end(); ++f)
    if (f.key() != "type" && f.key() != "fingers" && f.key() != "value" && f.key() != "active" &&
        f.key() != "pieces")
      throw_input_error(path, where + ": unknown key '" + f.key() + "'");
  if (!c.contains("type") || !c["type"].is_string()) throw_input_error(path, where + ": missing \"type\"");
  const std::string type = c["type"].get<std::string>();
  const std::size_t want = type == "between" || type == "hinge" ? 3 : 2;
  bool fingers_ok = c.contains("fingers") && c["fingers"].is_array() && c["fingers"].size() == want;
  for (std::size_t f = 0; fingers_ok && f < want; ++f) fingers_ok = c["fingers"][f].is_number_integer();
  if (!fingers_ok)
    throw_input_error(path, where + ": \"fingers\" must be " + std::to_string(want) + " finger numbers for " + type);
  std::string spec = type;
  for (std::size_t f = 0; f < want; ++f)
    spec.append(" ").append(std::to_string(c["fingers"][f].get<std::int64_t>()));
  if (type == "hinge") {
    bool ok = c.contains("value") && c["value"].is_array() && (c["value"].size() == 2 || c["value"].size() == 3);
    for (std::size_t f = 0; ok && f < c["value"].size(); ++f) ok = c["value"][f].is_number();
    if (!ok) throw_input_error(path, where + ": hinge \"value\" must be [RA, RB] or, in 3D, [RA, RB, H]");
    for (const auto& x : c["value"]) spec.append(" ").append(x.dump());
  } else if (type == "between") {
    if (c.contains("value")) {
      if (!c["value"].is_number()) throw_input_error(path, where + ": \"value\" must be a number (the ratio)");
      spec.append(" ").append(c["value"].dump());
    }
  } else {
    if (!c.contains("value") || !c["value"].is_number()) throw_input_error(path, where + ": missing \"value\"");
    spec.append(" ").append(c["value"].dump());
  }
  if (c.contains("pieces")) {
    if (type != "mindist" && type != "hinge")
      throw_input_error(path, where + ": \"pieces\" is for mindist and hinge constraints only");
    if (!c["pieces"].is_number_integer()) throw_input_error(path, where + ": \"pieces\" must be an integer");
    spec.append(" pieces=").append(std::to_string(c["pieces"].get<std::int64_t>()));
  }
  if (c.contains("active")) {
    if (type != "maxdist") throw_input_error(path, where + ": \"active\" is for maxdist constraints only");
    if (c["active"] == "toggleable") spec += " toggleable";
    else if (c["active"] != "always")
      throw_input_error(path, where + ": \"active\" must be \"always\" or \"toggleable\"");
  }
  return spec;
}

}  // namespace

std::string join_pieces(const std::vector<std::string>& paths) {
  std::string out;
  for (const auto& p : paths) out += (out.empty() ? "" : " + ") + p;
  return out;
}

Scene load_scene(const std::string& path, const ModelReader& models) {
  Scene scene;
  if (!is_scene_file(path)) {
    scene.object_path = path;
    scene.object = load_object(path);
    return scene;
  }
  const std::string text = read_input_file(path);
  const auto j = parse_input_json(text, path);
  struct Pending {
    std::string spec;
    std::string where;
  };
  std::vector<Pending> pending_constraints;  // checked once the finger count is known
  SceneObjectSource source;
  SceneFormation formation;
  bool has_formation = false, has_formation_settings = false;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& key = it.key();
    const auto& v = it.value();
    try {
      if (key == "object") {
        read_scene_object(path, v, scene, source);
      } else if (key == "formation") {
        read_scene_formation_points(path, v, formation);
        has_formation = true;
      } else if (key == "robust") {
        read_scene_robust(path, v, formation);
        has_formation_settings = true;
      } else if (key == "combined") {
        read_scene_combined(path, v, formation);
        has_formation_settings = true;
      } else if (key == "fingers") {
        // Compare as 64-bit values: get<int>() would wrap 4294967298 to 2.
        if (!v.is_number_integer() || v.get<std::int64_t>() < 2 || v.get<std::int64_t>() > 8 ||
            (v.is_number_unsigned() && v.get<std::uint64_t>() > 8))
          throw_input_error(path, "key 'fingers': expected an integer from 2 to 8, got " + v.dump());
        scene.fingers = static_cast<int>(v.get<std::int64_t>());
      } else if (key == "ghost_fingers") {
        if (!v.is_number_integer() || v.get<std::int64_t>() < 0 || v.get<std::int64_t>() > 4 ||
            (v.is_number_unsigned() && v.get<std::uint64_t>() > 4))
          throw_input_error(path, "key 'ghost_fingers': expected an integer from 0 to 4, got " + v.dump());
        scene.ghost_fingers = static_cast<int>(v.get<std::int64_t>());
      } else if (key == "mode") {
        if (!v.is_string() || (v != "squeeze" && v != "stretch" && v != "both"))
          throw_input_error(path, "key 'mode': expected \"squeeze\", \"stretch\" or \"both\"");
        scene.mode = v.get<std::string>();
      } else if (key == "dispersion") {
        read_scene_dispersion(path, v, scene);
      } else if (key == "constraints") {
        if (!v.is_array()) throw_input_error(path, "key 'constraints': expected a list");
        for (std::size_t k = 0; k < v.size(); ++k) {
          const std::string where = "constraint " + std::to_string(k);
          pending_constraints.push_back({constraint_spec(path, v[k], where), where});
        }
      } else if (key == "finger_radius") {
        if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0.0)
          throw_input_error(path, "key 'finger_radius': expected a number >= 0, got " + v.dump());
        scene.finger_radius = v.get<double>();
      } else if (key == "validation") {
        if (!v.is_object()) throw_input_error(path, "key 'validation': expected an object");
      } else {
        throw_input_error(path, "unknown key '" + key + "'");
      }
    } catch (const InputError& e) {
      throw InputError(e.what() + key_position(text, key));  // where the key is, for the user's editor
    }
  }
  for (const auto& c : pending_constraints) {
    try {
      add_constraints(scene, parse_constraint(c.spec, scene.fingers, &scene.ghost_fingers));
    } catch (const InputError& e) {
      throw_input_error(path, c.where + ": " + e.what());
    }
  }
  if (scene.object_path.empty()) throw_input_error(path, "missing key 'object'");
  if (has_formation_settings && !has_formation)
    throw_input_error(path, "keys 'robust' and 'combined' need the key 'formation' (the fingers to keep)");
  if (has_formation) scene.formation = std::move(formation);
  if (!source.model_path.empty()) {
    if (!models)
      throw_input_error(path, "key 'object': a MuJoCo model needs the importers (a build with MuJoCo), which this "
                              "reader of scenes lacks");
    ModelObject model;
    try {
      model = models(source.model_path, source.model_body);
    } catch (const InputError& e) {
      throw_input_error(path, std::string("key 'object': ") + e.what());
    }
    scene.object = std::move(model.object);
    scene.bounds = std::move(model.bounds);
  } else if (!source.inner_path.empty()) {
    try {
      scene.bounds = load_shape_bounds(source.inner_path, source.outer_path);
    } catch (const InputError& e) {
      throw_input_error(path, e.what());
    }
    scene.object = scene.bounds->inner;
    scene.object_path = source.inner_path + " .. " + source.outer_path;
  } else if (!source.piece_paths.empty()) {
    scene.object = load_object_pieces(source.piece_paths);
  } else {
    scene.object = load_object(scene.object_path);
  }
  if (scene.formation && static_cast<int>(scene.formation->points[0].size()) != scene.object.dimension)
    throw_input_error(path, "key 'formation': " + std::to_string(scene.formation->points[0].size()) +
                                " coordinates per finger for a " + std::to_string(scene.object.dimension) + "D object");
  return scene;
}

std::vector<FingerConstraint> parse_constraint(const std::string& spec, int fingers, int* ghost_fingers) {
  const int declared = fingers + (ghost_fingers != nullptr ? *ghost_fingers : 0);
  std::istringstream in(spec);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  if (words.empty()) throw InputError("constraint '" + spec + "': empty");
  const std::string& type = words[0];
  auto fail = [&](const std::string& what) { throw InputError("constraint '" + spec + "': " + what); };
  auto finger = [&](const std::string& w) {
    const std::optional<long> v = internal::whole_number<long>(w);
    if (!v || *v < 1 || *v > declared)
      fail("finger '" + w + "' is not a number from 1 to " + std::to_string(declared) +
           (declared > fingers ? " (" + std::to_string(declared - fingers) + " of them ghost fingers)" : ""));
    return static_cast<int>(*v) - 1;
  };
  auto number = [&](const std::string& w, const std::string& what) {
    const std::optional<double> v = internal::whole_number<double>(w);
    if (!v || !std::isfinite(*v)) fail(what + " '" + w + "' is not a number");
    return *v;
  };
  auto pieces = [&](const std::string& w) {
    const std::optional<long> p = internal::whole_number<long>(w.rfind("pieces=", 0) == 0 ? w.substr(7) : w);
    if (!p || *p < 3 || *p > 64) fail("pieces '" + w + "' is not a number from 3 to 64");
    return static_cast<int>(*p);
  };
  auto positive = [&](double d) {
    if (!(d > 0.0)) fail("the distance must be a positive number");
    return d;
  };
  std::vector<FingerConstraint> out;
  if (type == "maxdist" || type == "mindist") {
    const bool max = type == "maxdist";
    if (words.size() < 4 || words.size() > 5)
      fail(max ? "expected 'maxdist I J DISTANCE [toggleable|always]'" : "expected 'mindist I J DISTANCE [pieces=N]'");
    FingerConstraint c;
    c.kind = max ? FingerConstraint::Kind::kMaxDist : FingerConstraint::Kind::kMinDist;
    c.i = finger(words[1]);
    c.j = finger(words[2]);
    if (c.i == c.j) fail("the two fingers must differ");
    c.distance = positive(number(words[3], "distance"));
    if (words.size() == 5) {
      if (max) {
        if (words[4] == "toggleable") c.toggleable = true;
        else if (words[4] != "always") fail("expected 'toggleable' or 'always', got '" + words[4] + "'");
      } else {
        c.pieces = pieces(words[4]);
      }
    }
    out.push_back(c);
  } else if (type == "between") {
    if (words.size() < 4 || words.size() > 5) fail("expected 'between I J K [RATIO]' (finger K on the segment I-J)");
    FingerConstraint c;
    c.kind = FingerConstraint::Kind::kBetween;
    c.i = finger(words[1]);
    c.j = finger(words[2]);
    c.k = finger(words[3]);
    if (c.i == c.j || c.k == c.i || c.k == c.j) fail("the three fingers must differ");
    if (words.size() == 5) c.ratio = number(words[4], "ratio");
    if (!(c.ratio > 0.0 && c.ratio < 1.0)) fail("the ratio must be strictly between 0 and 1");
    out.push_back(c);
  } else if (type == "hinge") {
    // Section 6.4 as fixed distances: |x_I - x_J| = RA and |x_J - x_K| = RB,
    // each a maxdist and a mindist on the same pair (two rigid links jointed
    // at J). With H (3D): a new ghost finger G on the hinge axis, |x_J - x_G| = H,
    // |x_I - x_G| = sqrt(RA^2 + H^2), |x_K - x_G| = sqrt(RB^2 + H^2): both links
    // perpendicular to the axis J-G (two rigid triangles sharing J-G).
    if (words.size() < 6 || words.size() > 8) fail("expected 'hinge I J K RA RB [H] [pieces=N]'");
    const int i = finger(words[1]), j = finger(words[2]), k = finger(words[3]);
    if (i == j || j == k || i == k) fail("the three fingers must differ");
    const double ra = positive(number(words[4], "length")), rb = positive(number(words[5], "length"));
    std::optional<double> axis;
    int p = 12;
    for (std::size_t w = 6; w < words.size(); ++w) {
      if (words[w].rfind("pieces=", 0) == 0 && w + 1 == words.size()) {
        p = pieces(words[w]);
      } else if (w == 6) {
        const double h = number(words[w], "axis length H");
        if (!(h > 0.0)) fail("the axis length H must be a positive number");
        axis = h;
      } else {
        fail("expected 'hinge I J K RA RB [H] [pieces=N]'");
      }
    }
    std::vector<std::tuple<int, int, double>> fixed{{i, j, ra}, {j, k, rb}};
    if (axis) {
      if (ghost_fingers == nullptr) fail("the axis length H adds a ghost finger, which is not possible here");
      const int g = fingers + (*ghost_fingers)++;
      const double h = *axis;
      fixed.emplace_back(j, g, h);
      fixed.emplace_back(i, g, std::sqrt(ra * ra + h * h));
      fixed.emplace_back(k, g, std::sqrt(rb * rb + h * h));
    }
    for (const auto& [a, b, d] : fixed) {
      FingerConstraint mx, mn;
      mx.kind = FingerConstraint::Kind::kMaxDist;
      mn.kind = FingerConstraint::Kind::kMinDist;
      mx.i = mn.i = a;
      mx.j = mn.j = b;
      mx.distance = mn.distance = d;
      mn.pieces = p;
      if (axis) mx.hinge_axis_spec = mn.hinge_axis_spec = spec;
      out.push_back(mx);
      out.push_back(mn);
    }
  } else {
    fail("unknown type '" + type + "' (expected maxdist, mindist, between or hinge)");
  }
  return out;
}

void add_constraints(Scene& scene, const std::vector<FingerConstraint>& constraints) {
  for (const auto& c : constraints) {
    // A hinge axis's maxdists keep their tag (the roadmap reduces a private axis exactly).
    if (c.kind == FingerConstraint::Kind::kMaxDist && !c.toggleable && c.hinge_axis_spec.empty())
      scene.max_distances.push_back({c.i, c.j, c.distance});
    else scene.constraints.push_back(c);
  }
}

}  // namespace caging

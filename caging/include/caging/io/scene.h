#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "caging/solvers/dispersion.h"
#include "caging/roadmaps/n_finger_caging.h"
#include "caging/geometry/object.h"
#include "caging/geometry/shape_bounds.h"

namespace caging {

/// The formation a scene asks to keep (chapters VII-VIII): "formation":
/// [[x, y], ...] (3 numbers per finger for a 3D object), with the settings of
/// `caging robust` in "robust": {"p": 1 | 2 | "inf", "m": M, "M": M, "axis":
/// "z" | [ax, ay, az]} and of
/// `caging combined` in "combined": {"lambda": L, "lower": A | "-inf"}. The
/// commands' options override what is given here.
struct SceneFormation {
  std::vector<std::vector<double>> points;  ///< user frame, one list of coordinates per finger
  std::optional<std::string> p;             ///< "1", "2" or "inf"
  std::optional<int> m;
  std::optional<int> M;
  std::optional<std::string> axis;  ///< 3D: "x", "y", "z" or "ax,ay,az" (from [ax, ay, az])
  std::optional<double> lambda;
  std::optional<std::string> lower;  ///< a number or "-inf"
};

/// A scene's object given as a body of a MuJoCo model: "object": {"model":
/// FILE, "body": NAME}. The core reads no MJCF, so whoever can (the importers)
/// passes the reader to load_scene; the reader returns the body's object
/// (with shape bounds when a curved geom is approximated) and puts its notes
/// in object.notes.
struct ModelObject {
  Object object;                    ///< the inner bound when bounds are given
  std::optional<ShapeBounds> bounds;
};
using ModelReader = std::function<ModelObject(const std::string& model_path, const std::string& body)>;

/// What a run is about: an object and the caging settings. Loaded from a
/// scene JSON (DESIGN.md) or made from a bare object file with defaults.
struct Scene {
  std::string object_path;          ///< the object file, as the user would name it
  Object object;                    ///< with shape bounds: the inner bound
  /// Shape bounds (chapter V): "object": {"inner": FILE, "outer": FILE}, or
  /// made by growing the object for disc fingers. object == bounds->inner.
  std::optional<ShapeBounds> bounds;
  /// 2D: the object's holes and islands as loaded (user frame), kept when
  /// disc fingers replace the object by grown bounds (apply_request). Between
  /// shape bounds (given as files, or made by simplification) the outer
  /// bound's holes that lie in holes of the inner bound: a finger there is in
  /// a hole of every shape between them (the others count as filled: safe).
  std::vector<NestedRing> nested_rings;
  /// 3D: the object's enclosed voids as loaded, kept as nested_rings are.
  std::vector<TriangleMesh> voids;
  /// What replaced a dense 2D object by conservative bounds (--tolerance, or
  /// --max-vertices exceeded), for the run's notes; empty when nothing did.
  std::string simplification;
  double finger_radius = 0.0;       ///< disc finger radius (0: point fingers), the scene's units
  int fingers = 2;
  /// Ghost fingers (section 6.4), numbered fingers + 1 ..: in constraints
  /// only; the 'ghost_fingers' key declares them, each 3D 'hinge ... H' adds one.
  int ghost_fingers = 0;
  std::optional<std::string> mode;  ///< "squeeze", "stretch" or "both" when the scene says
  std::string dispersion = "distance";
  DispersionParams dispersion_params;
  std::vector<DistanceConstraint> max_distances;  ///< always-active maxdist constraints
  std::vector<FingerConstraint> constraints;      ///< the others: toggleable maxdist, mindist, between
  std::optional<SceneFormation> formation;        ///< "formation" (with "robust", "combined")
};

/// Parses a command-line constraint (fingers numbered from 1):
///   maxdist I J D [toggleable|always]   |x_I - x_J| <= D
///   mindist I J D [pieces=N]            |x_I - x_J| >= D (N convex pieces, default 12)
///   between I J K [C]                   x_K = (1 - C) x_I + C x_J (C default 0.5)
///   hinge I J K RA RB [pieces=N]        |x_I - x_J| = RA, |x_J - x_K| = RB (maxdist + mindist each)
///   hinge I J K RA RB H [pieces=N]      3D: also a new ghost finger G (number fingers + *ghost_fingers + 1)
///                                       on the axis: |x_J - x_G| = H, |x_I - x_G| = sqrt(RA^2 + H^2),
///                                       |x_K - x_G| = sqrt(RB^2 + H^2) (section 6.4); ++*ghost_fingers
/// Fingers 1 .. fingers are real, fingers + 1 .. fingers + *ghost_fingers the
/// ghosts declared so far (ghost_fingers may be null: none, and no H).
/// Throws InputError naming the problem (unknown type, bad numbers).
[[nodiscard]] std::vector<FingerConstraint> parse_constraint(const std::string& spec, int fingers,
                                                             int* ghost_fingers = nullptr);

/// Adds parsed constraints: always-active maxdist to max_distances (except a
/// 3D hinge axis's, which keep their tag in constraints), the rest to constraints.
void add_constraints(Scene& scene, const std::vector<FingerConstraint>& constraints);

/// True when the file is a scene (a JSON object with an "object" key).
[[nodiscard]] bool is_scene_file(const std::string& path);

/// Loads a scene file, or an object file as a scene with default settings.
/// Object paths in a scene are relative to the scene file. Unknown keys and
/// settings this version cannot honour are InputErrors naming the key; a
/// model object without a reader is one too.
[[nodiscard]] Scene load_scene(const std::string& path, const ModelReader& models = {});

/// How a scene names an object given as pieces: "a.off + b.off".
[[nodiscard]] std::string join_pieces(const std::vector<std::string>& paths);

}  // namespace caging

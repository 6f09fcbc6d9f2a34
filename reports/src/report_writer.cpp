// report.json and index.html from the objects' reports.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>

#include "caging/reports/report.h"

namespace caging::reports {
namespace {

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string fmt(double v, const char* f = "%.6g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

Json settings_json(const ReportOptions& o) {
  Json engines = Json::array();
  if (o.mujoco) engines.push_back("mujoco");
  if (o.bullet) engines.push_back("bullet");
  return Json{{"checked_sets_per_mode", o.checked_sets},
              {"figure_sets", o.figure_sets},
              {"crosscheck",
               Json{{"enabled", o.crosscheck},
                    {"eps", o.crosscheck_eps},
                    {"planner", "RRTConnect"},
                    {"iterations_per_run", o.crosscheck_iterations},
                    {"seconds_per_run_cap", o.crosscheck_time},
                    {"perturbed", o.crosscheck_perturbed}}},
              {"physics",
               Json{{"enabled", o.physics},
                    {"engines", engines},
                    {"trials", o.trials},
                    {"seconds", o.seconds},
                    {"margin", o.margin},
                    {"exceed_factor", o.exceed_factor}}},
              {"seed", o.seed},
              {"figure_size", Json::array({o.width, o.height})},
              {"snapshot_size", Json::array({o.snapshot_width, o.snapshot_height})},
              {"frames", o.frames}};
}

// "e/t" escapes over trials for one engine, with invalid trials named.
std::string escapes(const Json& phys, const char* side, const char* engine) {
  if (!phys.contains(side) || !phys[side].contains(engine)) return "-";
  const Json& e = phys[side][engine];
  std::string s = std::to_string(e["escapes"].get<int>()) + "/" + std::to_string(e["trials"].get<int>());
  if (e["invalid"].get<int>() > 0) s += " (" + std::to_string(e["invalid"].get<int>()) + " invalid)";
  return s;
}

std::string verdict_cell(const std::string& v) {
  const char* cls = v == "pass" ? "pass" : v == "fail" ? "fail" : "inconclusive";
  return "<td class=\"" + std::string(cls) + "\">" + esc(v) + "</td>";
}

// A tightness failure means the sampler found no escape just above the
// critical value in its budget: a warning, not a wrong cage.
std::string tightness_cell(const std::string& v) {
  if (v == "fail") return "<td class=\"inconclusive\">no escape found (warning)</td>";
  return verdict_cell(v);
}

void gallery(std::ostringstream& h, const Json& images) {
  h << "<div class=\"gallery\">\n";
  for (const auto& im : images) {
    const std::string file = im["file"].get<std::string>();
    h << "<figure><a href=\"" << esc(file) << "\"><img src=\"" << esc(file) << "\" width=\""
      << im["width"].get<int>() / 2 << "\" height=\"" << im["height"].get<int>() / 2 << "\" alt=\""
      << esc(im["caption"].get<std::string>()) << "\"></a><figcaption>" << esc(im["caption"].get<std::string>())
      << "</figcaption></figure>\n";
  }
  h << "</div>\n";
}

// A cross-check's two verdict cells, or dashes.
std::string check_cells(const Json& set) {
  if (!set.contains("crosscheck")) return "<td>-</td><td>-</td>";
  return verdict_cell(set["crosscheck"]["consistency"].get<std::string>()) +
         tightness_cell(set["crosscheck"]["tightness"].get<std::string>());
}

// The four physics cells (escapes within and exceeded, per engine), or why not.
std::string physics_cells(const Json& set) {
  if (!set.contains("physics")) return "<td>-</td><td>-</td><td>-</td><td>-</td>";
  const Json& p = set["physics"];
  if (p.contains("skipped")) return "<td class=\"l\" colspan=\"4\">skipped: " + esc(p["skipped"].get<std::string>()) + "</td>";
  return "<td>" + escapes(p, "within", "mujoco") + "</td><td>" + escapes(p, "within", "bullet") + "</td><td>" +
         escapes(p, "exceeded", "mujoco") + "</td><td>" + escapes(p, "exceeded", "bullet") + "</td>";
}

constexpr const char* kPhysicsHeads =
    "<th>MuJoCo escapes within</th><th>Bullet escapes within</th><th>MuJoCo escapes exceeded</th>"
    "<th>Bullet escapes exceeded</th>";

std::string figure_cell(const Json& set) {
  if (!set.contains("figure")) return "<td></td>";
  return "<td class=\"l\"><a href=\"" + esc(set["figure"].get<std::string>()) + "\">figure</a></td>";
}

// "(x, y)" or "(x, y, z)": a point of any dimension.
std::string point_text(const Json& p) {
  std::string t = "(";
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (k > 0) t += ", ";
    t += fmt(p[k].get<double>());
  }
  return t + ")";
}

std::string formation_text(const Json& formation) {
  std::string t;
  for (const auto& p : formation) {
    if (!t.empty()) t += ", ";
    t += point_text(p);
  }
  return t;
}

// The kept-formation sets of one object: robust (chapter VIII), combined (VII).
void formation_tables(std::ostringstream& h, const Json& d) {
  if (d.contains("robust")) {
    const Json& r = d["robust"];
    h << "<h3>Robust cages of the formation " << esc(formation_text(r["formation"]))
      << (r.contains("axis") ? ", turning about " + esc(point_text(r["axis"])) : std::string()) << "</h3>\n<p>p = "
      << esc(r["p"].get<std::string>()) << ", m = " << r["m"] << ", M = " << r["M"] << ": "
      << r["solution_sets"].size()
      << " solution sets. While the fingers' displacement from the formation (under some rigid motion) stays below "
         "the tolerance in the p-norm, the object cannot escape. Tolerances are lower bounds";
    if (r.contains("crosscheck_eps"))
      h << "; the cross-check looks for no escape at t(1-" << fmt(r["crosscheck_eps"].get<double>())
        << ") and an escape at t(1+" << fmt(r["crosscheck_eps"].get<double>()) << ")";
    h << ".</p>\n";
    if (!r["solution_sets"].empty()) {
      h << "<table>\n<tr><th>set</th><th>tolerance</th><th>least deformation</th><th>quality</th>"
           "<th>consistency</th><th>tightness</th>"
        << kPhysicsHeads << "<th class=\"l\">figure</th></tr>\n";
      for (const auto& s : r["solution_sets"])
        h << "<tr><td>" << s["id"] << "</td><td>" << fmt(s["tolerance"].get<double>()) << "</td><td>"
          << fmt(s["min_deformation"].get<double>()) << "</td><td>" << fmt(s["quality"].get<double>()) << "</td>"
          << check_cells(s) << physics_cells(s) << figure_cell(s) << "</tr>\n";
      h << "</table>\n";
    }
  }
  if (d.contains("combined")) {
    const Json& c = d["combined"];
    const std::string lower = c["lower"].is_string() ? c["lower"].get<std::string>() : fmt(c["lower"].get<double>());
    h << "<h3>Combined squeezing-stretching cages</h3>\n<p>delta_p^2 of the formation, lambda "
      << fmt(c["lambda"].get<double>()) << ", lower bound " << esc(lower) << ": " << c["solution_sets"].size()
      << " solution sets. While the dispersion stays in [lower bound, critical value), the object cannot "
         "escape.</p>\n";
    if (!c["solution_sets"].empty()) {
      h << "<table>\n<tr><th>set</th><th>critical value</th><th>least dispersion</th><th>quality</th>"
           "<th>consistency</th><th>tightness</th>"
        << kPhysicsHeads << "<th class=\"l\">figure</th></tr>\n";
      for (const auto& s : c["solution_sets"])
        h << "<tr><td>" << s["id"] << "</td><td>" << fmt(s["critical_value"].get<double>())
          << (s["capped"].get<bool>() ? " (cap)" : "") << "</td><td>" << fmt(s["min_dispersion"].get<double>())
          << "</td><td>" << fmt(s["quality"].get<double>()) << "</td>" << check_cells(s) << physics_cells(s)
          << figure_cell(s) << "</tr>\n";
      h << "</table>\n";
    }
  }
}

}  // namespace

std::string object_name(const std::string& path, std::vector<std::string>& taken) {
  std::string stem = std::filesystem::path(path).stem().string();
  std::string base;
  for (char c : stem) base += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
  if (base.empty()) base = "object";
  std::string name = base;
  for (int k = 2; std::find(taken.begin(), taken.end(), name) != taken.end(); ++k) name = base + "_" + std::to_string(k);
  taken.push_back(name);
  return name;
}

Json report_json(const std::vector<ObjectReport>& objects, const ReportOptions& options, double total_seconds) {
  Json j;
  j["report"] = "caging report";
  j["settings"] = settings_json(options);
  Json list = Json::array();
  for (const auto& o : objects) list.push_back(o.data);
  j["objects"] = list;
  if (options.timing) {
    // Wall-clock seconds vary from run to run; they are only here when asked for.
    Json t;
    t["total_seconds"] = total_seconds;
    Json per = Json::object();
    for (const auto& o : objects) per[o.data["name"].get<std::string>()] = o.timings;
    t["objects"] = per;
    j["timings"] = t;
  }
  return j;
}

std::string report_html(const std::vector<ObjectReport>& objects, const ReportOptions& o, double total_seconds) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>caging report</title>\n<style>\n"
       "body{font-family:sans-serif;margin:1.5em;max-width:1300px;color:#222}\n"
       "table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #bbb;padding:2px 6px;text-align:right}\n"
       "th{background:#eee}td.l,th.l{text-align:left}.pass{background:#d8f0d8}.fail{background:#f4c8c8}"
       ".inconclusive{background:#f4ecc8}\n.gallery{display:flex;flex-wrap:wrap;gap:10px}figure{margin:0;"
       "max-width:330px}figcaption{font-size:0.8em}\nsection{border-top:2px solid #888;margin-top:1.5em}\n"
       "</style>\n</head>\n<body>\n<h1>caging report</h1>\n";
  h << "<p>" << objects.size() << " objects, " << fmt(total_seconds, "%.1f")
    << " s wall clock. Numbers are in each object's own units; <code>report.json</code> beside this page has all of "
       "them (timings only with <code>--timing</code>).</p>\n";
  h << "<h2>Limits of this run</h2>\n<ul>\n";
  h << "<li>Cages: every solution set is listed. Cross-check and physics run on the first " << o.checked_sets
    << " sets of each mode (the sets are ordered by decreasing quality); figures for the first " << o.figure_sets
    << " sets of each object and for every checked set.</li>\n";
  h << "<li>OMPL cross-check (RRTConnect): " << o.crosscheck_iterations << " iterations per run (capped at "
    << fmt(o.crosscheck_time) << " s), eps " << fmt(o.crosscheck_eps) << ", " << o.crosscheck_perturbed
    << " perturbed start(s) besides the representative; consistency: no escape at c(1-eps) (squeeze) / c(1+eps) "
       "(stretch); tightness: an escape at c(1+eps) / c(1-eps). With so short a budget an inconclusive or failed "
       "tightness is a limit of the sampler, not of the cage."
    << (o.crosscheck ? "" : " (disabled)") << "</li>\n";
  h << "<li>Physics: " << o.trials << " trials per engine of " << fmt(o.seconds) << " s, margin " << fmt(o.margin)
    << " (within tolerance: squeeze below c(1-m), stretch above c(1+m); the exceeded control opens to c x "
    << fmt(o.exceed_factor) << " and follows a searched escape path). Escapes within tolerance would contradict the "
       "cage; escapes in the exceeded control show that the experiment can detect an escape."
    << (o.physics ? "" : " (disabled)") << "</li>\n";
  h << "<li>Seed " << o.seed << ".</li>\n</ul>\n";

  h << "<h2>Summary</h2>\n<table>\n<tr><th class=\"l\">object</th><th>dim</th><th>vertices</th><th>squeeze sets</th>"
       "<th>stretch sets</th><th>cross-check failures</th><th>escapes within tolerance</th><th>seconds</th></tr>\n";
  for (const auto& ob : objects) {
    const Json& d = ob.data;
    int sq = 0, st = 0, fails = 0, within = 0;
    for (const auto& s : d["solution_sets"]) {
      (s["mode"] == "squeeze" ? sq : st)++;
      if (s.contains("crosscheck") && s["crosscheck"].value("consistency", "") == "fail") ++fails;
      if (s.contains("physics") && s["physics"].contains("within"))
        for (const auto& [engine, r] : s["physics"]["within"].items()) within += r["escapes"].get<int>();
    }
    for (const char* part : {"robust", "combined"})
      if (d.contains(part))
        for (const auto& s : d[part]["solution_sets"]) {
          if (s.contains("crosscheck") && s["crosscheck"].value("consistency", "") == "fail") ++fails;
          if (s.contains("physics") && s["physics"].contains("within"))
            for (const auto& [engine, r] : s["physics"]["within"].items()) within += r["escapes"].get<int>();
        }
    const std::string name = d["name"].get<std::string>();
    h << "<tr><td class=\"l\"><a href=\"#" << esc(name) << "\">" << esc(name) << "</a></td><td>" << d["dimension"]
      << "</td><td>" << d["vertices"] << "</td><td>" << sq << "</td><td>" << st << "</td><td>" << fails << "</td><td>"
      << within << "</td><td>" << fmt(ob.timings.value("total", 0.0), "%.1f") << "</td></tr>\n";
  }
  h << "</table>\n";

  for (const auto& ob : objects) {
    const Json& d = ob.data;
    const std::string name = d["name"].get<std::string>();
    h << "<section id=\"" << esc(name) << "\">\n<h2>" << esc(name) << "</h2>\n";
    h << "<p><code>" << esc(d["object"].get<std::string>()) << "</code>: " << d["dimension"] << "D, " << d["vertices"]
      << " vertices, " << d["fingers"] << " fingers, dispersion " << esc(d["dispersion"].get<std::string>()) << "; "
      << d["stats"]["workspace_cells"] << " convex cells, " << d["stats"]["workspace_cells_fine"] << " simplices, "
      << d["solution_sets"].size() << " solution sets.</p>\n";
    if (!d["notes"].empty()) {
      h << "<ul>\n";
      for (const auto& n : d["notes"]) h << "<li>" << esc(n.get<std::string>()) << "</li>\n";
      h << "</ul>\n";
    }
    if (!d["solution_sets"].empty()) {
      h << "<table>\n<tr><th>set</th><th class=\"l\">mode</th><th>critical value</th><th>quality</th><th>grasps</th>"
           "<th>consistency</th><th>tightness</th><th>MuJoCo escapes within</th><th>Bullet escapes within</th>"
           "<th>MuJoCo escapes exceeded</th><th>Bullet escapes exceeded</th><th class=\"l\">figure</th></tr>\n";
      for (const auto& s : d["solution_sets"]) {
        h << "<tr><td>" << s["id"] << "</td><td class=\"l\">" << esc(s["mode"].get<std::string>()) << "</td><td>"
          << fmt(s["critical_value"].get<double>()) << "</td><td>" << fmt(s["quality"].get<double>()) << "</td><td>"
          << (s.contains("grasps") ? std::to_string(s["grasps"].get<int>()) : std::string("-")) << "</td>";
        if (s.contains("crosscheck") && s["crosscheck"].contains("consistency")) {
          h << verdict_cell(s["crosscheck"]["consistency"].get<std::string>())
            << tightness_cell(s["crosscheck"]["tightness"].get<std::string>());
        } else if (s.contains("crosscheck")) {
          h << "<td class=\"l\" colspan=\"2\">" << esc(s["crosscheck"]["error"].get<std::string>()) << "</td>";
        } else {
          h << "<td>-</td><td>-</td>";
        }
        h << physics_cells(s) << figure_cell(s) << "</tr>\n";
      }
      h << "</table>\n";
    }
    if (d.contains("hole_cages")) {  // a finger in the hole cages the object at every dispersion
      h << "<h3>Hole cages</h3>\n<table>\n<tr><th>hole</th><th>polygon</th><th class=\"l\">point</th>"
           "<th>clearance</th>"
        << kPhysicsHeads << "</tr>\n";
      for (const auto& c : d["hole_cages"])
        h << "<tr><td>" << c["hole"] << "</td><td>" << (c["polygon"].is_null() ? std::string("-") : c["polygon"].dump())
          << "</td><td class=\"l\">(" << fmt(c["point"][0].get<double>()) << ", " << fmt(c["point"][1].get<double>())
          << ")</td><td>" << fmt(c["clearance"].get<double>()) << "</td>" << physics_cells(c) << "</tr>\n";
      h << "</table>\n";
    }
    formation_tables(h, d);
    h << "<h3>Figures</h3>\n";
    gallery(h, d["figures"]);
    h << "<h3>Snapshots</h3>\n";
    gallery(h, d["snapshots"]);
    h << "<h3>Timings (wall clock, seconds)</h3>\n<table><tr>";
    for (const auto& [k, v] : ob.timings.items()) h << "<th>" << esc(k) << "</th>";
    h << "</tr><tr>";
    for (const auto& [k, v] : ob.timings.items()) h << "<td>" << fmt(v.get<double>(), "%.2f") << "</td>";
    h << "</tr></table>\n</section>\n";
  }
  h << "</body>\n</html>\n";
  return h.str();
}

std::vector<std::string> referenced_files(const std::string& html) {
  std::vector<std::string> out;
  std::set<std::string> seen;
  static const std::regex attr(R"re((?:src|href)="([^"#][^"]*)")re");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), attr); it != std::sregex_iterator(); ++it) {
    const std::string f = (*it)[1].str();
    if (seen.insert(f).second) out.push_back(f);
  }
  return out;
}

}  // namespace caging::reports

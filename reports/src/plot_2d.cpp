#include "caging/reports/plot_2d.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include <cairo.h>

namespace caging::reports {
namespace {

// Owns a Cairo surface and its context.
class Canvas {
 public:
  Canvas(int w, int h) : surface_(cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h)), cr_(cairo_create(surface_)) {
    if (cairo_status(cr_) != CAIRO_STATUS_SUCCESS) throw std::runtime_error("cairo: cannot create the canvas");
  }
  ~Canvas() {
    cairo_destroy(cr_);
    cairo_surface_destroy(surface_);
  }
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;
  cairo_t* cr() { return cr_; }
  Image image() {
    cairo_surface_flush(surface_);
    const int w = cairo_image_surface_get_width(surface_), h = cairo_image_surface_get_height(surface_);
    const int stride = cairo_image_surface_get_stride(surface_);
    const unsigned char* data = cairo_image_surface_get_data(surface_);
    Image out(w, h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        // CAIRO_FORMAT_RGB24: native-endian 32-bit words 0x00RRGGBB.
        std::uint32_t px;
        std::memcpy(&px, data + static_cast<std::size_t>(y) * stride + 4 * static_cast<std::size_t>(x), 4);
        const std::size_t i = (static_cast<std::size_t>(y) * w + x) * 3;
        out.rgb[i] = static_cast<std::uint8_t>(px >> 16);
        out.rgb[i + 1] = static_cast<std::uint8_t>(px >> 8);
        out.rgb[i + 2] = static_cast<std::uint8_t>(px);
      }
    return out;
  }

 private:
  cairo_surface_t* surface_;
  cairo_t* cr_;
};

Vec2 v2(const Eigen::VectorXd& p) { return Vec2(p[0], p[1]); }

void set(cairo_t* cr, const std::array<double, 3>& c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c[0], c[1], c[2], alpha);
}

}  // namespace

Vec2 PlotView::to_pixel(const Vec2& p) const {
  return Vec2(0.5 * width + (p.x() - centre.x()) * scale, 0.5 * height - (p.y() - centre.y()) * scale);
}

std::array<double, 3> finger_colour(int k) {
  static const std::array<double, 3> colours[] = {
      {0.15, 0.35, 0.85}, {0.85, 0.15, 0.35}, {0.15, 0.65, 0.30}, {0.60, 0.30, 0.80}};
  return colours[static_cast<std::size_t>(k) % 4];
}

std::array<double, 3> object_colour() { return {0.62, 0.62, 0.62}; }

PlotView fit_view(const Object& object, const std::vector<Vec2>& extra, int width, int height, double margin) {
  if (object.dimension != 2) throw std::invalid_argument("fit_view: 2D objects only");
  if (width < 16 || height < 16 || width > 8192 || height > 8192)
    throw std::invalid_argument("plot: picture size must be 16 to 8192 pixels a side, got " + std::to_string(width) +
                                "x" + std::to_string(height));
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& polygon : object.polygons)
    for (const auto& p : polygon) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  for (const auto& p : extra) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  PlotView v;
  v.width = width;
  v.height = height;
  v.centre = 0.5 * (lo + hi);
  const Vec2 size = (hi - lo).cwiseMax(Vec2::Constant(1e-9));
  const double usable = 1.0 - 2.0 * margin;
  v.scale = std::min(usable * width / size.x(), usable * height / size.y());
  return v;
}

Image plot_figure(const Object& object, const PlotFigure& figure, const PlotView& view) {
  if (object.dimension != 2) throw std::invalid_argument("plot_figure: 2D objects only");
  Canvas canvas(view.width, view.height);
  cairo_t* cr = canvas.cr();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  const double unit = std::max(1.0, std::min(view.width, view.height) / 400.0);  // line width scale
  auto move = [&](const Vec2& p) {
    const Vec2 q = view.to_pixel(p);
    cairo_move_to(cr, q.x(), q.y());
  };
  auto line = [&](const Vec2& p) {
    const Vec2 q = view.to_pixel(p);
    cairo_line_to(cr, q.x(), q.y());
  };
  // Regions: translucent fill (one path per finger, so the union has no seams), then the outline.
  for (std::size_t k = 0; k < figure.regions.size(); ++k) {
    const auto& r = figure.regions[k];
    cairo_new_path(cr);
    for (const auto& t : r.triangles) {
      move(t[0]);
      line(t[1]);
      line(t[2]);
      cairo_close_path(cr);
    }
    cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
    set(cr, finger_colour(static_cast<int>(k)), 0.18);
    cairo_fill(cr);
    cairo_new_path(cr);
    for (const auto& e : r.outline) {
      move(e[0]);
      line(e[1]);
    }
    set(cr, finger_colour(static_cast<int>(k)), 0.9);
    cairo_set_line_width(cr, 1.5 * unit);
    cairo_stroke(cr);
    for (const auto& p : r.points) {
      const Vec2 q = view.to_pixel(p);
      cairo_arc(cr, q.x(), q.y(), 1.5 * unit, 0, 2 * M_PI);
      cairo_fill(cr);
    }
  }
  // The object, shaded, on top of the regions (regions lie in the free space anyway).
  cairo_new_path(cr);
  std::vector<const std::vector<Vec2>*> rings;  // outlines, then holes and islands: even-odd fills them by level
  for (const auto& polygon : object.polygons) rings.push_back(&polygon);
  for (const auto& ring : object.nested) rings.push_back(&ring.points);
  for (const auto* polygon : rings) {
    move(polygon->front());
    for (std::size_t i = 1; i < polygon->size(); ++i) line((*polygon)[i]);
    cairo_close_path(cr);
  }
  set(cr, object_colour());
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_EVEN_ODD);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
  cairo_set_line_width(cr, 1.2 * unit);
  cairo_stroke(cr);
  // Escape path: one polyline per finger.
  if (figure.path.size() >= 2) {
    const std::size_t fingers = figure.path.front().size();
    for (std::size_t f = 0; f < fingers; ++f) {
      cairo_new_path(cr);
      move(v2(figure.path.front()[f]));
      for (std::size_t i = 1; i < figure.path.size(); ++i) line(v2(figure.path[i][f]));
      set(cr, finger_colour(static_cast<int>(f)), 0.95);
      cairo_set_line_width(cr, 1.8 * unit);
      const double dash[] = {5.0 * unit, 3.0 * unit};
      cairo_set_dash(cr, dash, 2, 0);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
      const Vec2 end = view.to_pixel(v2(figure.path.back()[f]));  // open circle at the end
      cairo_arc(cr, end.x(), end.y(), 3.5 * unit, 0, 2 * M_PI);
      cairo_set_line_width(cr, 1.5 * unit);
      cairo_stroke(cr);
    }
  }
  // Placements: a filled dot per finger, a thin line between the fingers, the label.
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 11.0 * unit);
  for (const auto& pl : figure.placements) {
    if (pl.fingers.size() >= 2) {
      cairo_new_path(cr);
      move(v2(pl.fingers[0]));
      for (std::size_t f = 1; f < pl.fingers.size(); ++f) line(v2(pl.fingers[f]));
      cairo_set_source_rgba(cr, 0.1, 0.1, 0.1, 0.5);
      cairo_set_line_width(cr, 0.8 * unit);
      cairo_stroke(cr);
    }
    for (std::size_t f = 0; f < pl.fingers.size(); ++f) {
      const Vec2 q = view.to_pixel(v2(pl.fingers[f]));
      cairo_new_path(cr);
      cairo_arc(cr, q.x(), q.y(), 3.5 * unit, 0, 2 * M_PI);
      set(cr, finger_colour(static_cast<int>(f)));
      cairo_fill_preserve(cr);
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_set_line_width(cr, 0.8 * unit);
      cairo_stroke(cr);
    }
    if (!pl.label.empty() && !pl.fingers.empty()) {
      const Vec2 q = view.to_pixel(v2(pl.fingers[0]));
      cairo_move_to(cr, q.x() + 5 * unit, q.y() - 5 * unit);
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_show_text(cr, pl.label.c_str());
    }
  }
  // The formation: a cross per finger, and its circle dashed.
  for (std::size_t f = 0; f < figure.crosses.size(); ++f) {
    const PlotCross& c = figure.crosses[f];
    const Vec2 q = view.to_pixel(c.at);
    const double arm = 4.5 * unit;
    cairo_new_path(cr);
    cairo_move_to(cr, q.x() - arm, q.y() - arm);
    cairo_line_to(cr, q.x() + arm, q.y() + arm);
    cairo_move_to(cr, q.x() - arm, q.y() + arm);
    cairo_line_to(cr, q.x() + arm, q.y() - arm);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1.4 * unit);
    cairo_stroke(cr);
    if (c.radius > 0) {
      cairo_new_path(cr);
      cairo_arc(cr, q.x(), q.y(), c.radius * view.scale, 0, 2 * M_PI);
      set(cr, finger_colour(static_cast<int>(f)), 0.9);
      const double dash[] = {4.0 * unit, 2.5 * unit};
      cairo_set_dash(cr, dash, 2, 0);
      cairo_set_line_width(cr, 1.2 * unit);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
    }
  }
  if (!figure.caption.empty()) {
    cairo_set_font_size(cr, 13.0 * unit);
    cairo_move_to(cr, 8 * unit, 18 * unit);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_show_text(cr, figure.caption.c_str());
  }
  return canvas.image();
}

}  // namespace caging::reports

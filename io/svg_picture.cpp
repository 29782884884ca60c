#include "msp/io/svg_picture.h"

#include "msp/io/atomic_file.h"
#include "msp/core/errors.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace msp {

namespace {

std::string number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.8g", v == 0 ? 0.0 : v);  // no "-0"
  return buffer;
}

std::string point_text(const Eigen::Vector2d& p) { return "(" + number(p.x()) + ", " + number(p.y()) + ")"; }

std::string hex(const SvgColour& c) {
  char buffer[8];
  auto byte = [](double v) { return static_cast<int>(std::lround(255 * v)); };
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", byte(c.x()), byte(c.y()), byte(c.z()));
  return buffer;
}

std::string escape_xml(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char ch : text) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += ch;
    }
  }
  return out;
}

//! Validates the picture (throwing InvalidInput with `prefix`) and collects the bounding box.
class Checker {
 public:
  explicit Checker(std::string prefix) : prefix_(std::move(prefix)) {}
  [[noreturn]] void fail(const std::string& what) const { throw InvalidInput(prefix_ + what); }

  void point(const Eigen::Vector2d& p, const std::string& where, bool extend = true) {
    if (!p.allFinite()) fail(where + " is " + point_text(p) + ": not finite");
    if (!extend) return;
    lo_ = lo_.cwiseMin(p);
    hi_ = hi_.cwiseMax(p);
    any_ = true;
  }
  void colour(const SvgColour& c, const std::string& where) const {
    if (!(c.allFinite() && c.minCoeff() >= 0 && c.maxCoeff() <= 1))
      fail(where + " (" + number(c.x()) + ", " + number(c.y()) + ", " + number(c.z()) + ") is outside [0,1]");
  }
  void positive(double v, const std::string& where) const {
    if (!(std::isfinite(v) && v > 0)) fail(where + " " + number(v) + " is not a positive number");
  }
  void unit(double v, const std::string& where) const {
    if (!(v >= 0 && v <= 1)) fail(where + " " + number(v) + " is outside [0,1]");
  }

  bool any() const { return any_; }
  const Eigen::Vector2d& lo() const { return lo_; }
  const Eigen::Vector2d& hi() const { return hi_; }

 private:
  std::string prefix_;
  Eigen::Vector2d lo_ = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi_ = Eigen::Vector2d::Constant(-std::numeric_limits<double>::infinity());
  bool any_ = false;
};

void check_picture(const SvgPicture& picture, const SvgOptions& options, Checker& c) {
  std::string why;
  if (!options.is_valid(&why)) c.fail("invalid options: " + why);
  for (std::size_t l = 0; l < picture.triangle_layers.size(); ++l) {
    const SvgTriangleLayer& layer = picture.triangle_layers[l];
    const std::string name = "triangle layer " + std::to_string(l) + ": ";
    for (std::size_t i = 0; i < layer.points.size(); ++i)
      c.point(layer.points[i], name + "point " + std::to_string(i), false);
    for (std::size_t f = 0; f < layer.triangles.size(); ++f)
      for (int k : layer.triangles[f]) {
        if (k < 0 || static_cast<std::size_t>(k) >= layer.points.size())
          c.fail(name + "triangle " + std::to_string(f) + " has point index " + std::to_string(k) + ", outside [0, " +
                 std::to_string(layer.points.size()) + ")");
        c.point(layer.points[static_cast<std::size_t>(k)], name + "point " + std::to_string(k));
      }
    if (!layer.face_fills.empty() && layer.face_fills.size() != layer.triangles.size())
      c.fail(name + "face_fills has " + std::to_string(layer.face_fills.size()) + " entries for " +
             std::to_string(layer.triangles.size()) + " triangles");
    c.colour(layer.fill, name + "fill");
    for (std::size_t f = 0; f < layer.face_fills.size(); ++f)
      c.colour(layer.face_fills[f], name + "face fill " + std::to_string(f));
    c.unit(layer.fill_opacity, name + "fill opacity");
    if (layer.stroke) {
      c.colour(*layer.stroke, name + "stroke");
      c.positive(layer.stroke_width, name + "stroke width");
    }
  }
  for (std::size_t l = 0; l < picture.polylines.size(); ++l) {
    const SvgPolyline& line = picture.polylines[l];
    const std::string name = "polyline " + std::to_string(l) + ": ";
    if (line.points.size() < 2) c.fail(name + "has " + std::to_string(line.points.size()) + " points, needs 2");
    for (std::size_t i = 0; i < line.points.size(); ++i) c.point(line.points[i], name + "point " + std::to_string(i));
    c.colour(line.colour, name + "colour");
    c.positive(line.width, name + "width");
    c.unit(line.opacity, name + "opacity");
  }
  for (std::size_t l = 0; l < picture.markers.size(); ++l) {
    const SvgMarkers& markers = picture.markers[l];
    const std::string name = "markers " + std::to_string(l) + ": ";
    for (std::size_t i = 0; i < markers.points.size(); ++i)
      c.point(markers.points[i], name + "point " + std::to_string(i));
    c.colour(markers.colour, name + "colour");
    c.positive(markers.radius, name + "radius");
  }
  for (std::size_t l = 0; l < picture.labels.size(); ++l) {
    const SvgLabel& label = picture.labels[l];
    const std::string name = "label " + std::to_string(l) + ": ";
    c.point(label.position, name + "position");
    c.colour(label.colour, name + "colour");
    c.positive(label.font_size, name + "font size");
  }
  if (!c.any()) c.fail("the picture is empty (no triangles, polylines, markers or labels)");
}

//! Output coordinates: x as is, y negated (the SVG y axis points down).
class Canvas {
 public:
  Canvas(const Checker& c, const SvgOptions& options) {
    const Eigen::Vector2d extent = c.hi() - c.lo();
    double size = extent.maxCoeff();
    if (!(size > 0)) size = 1;  // a single point or a straight vertical/horizontal picture
    const double margin = options.margin * size;
    const Eigen::Vector2d centre = 0.5 * (c.lo() + c.hi());
    width_ = (extent.x() > 0 ? extent.x() : size) + 2 * margin;  // a zero extent gets the other one
    height_ = (extent.y() > 0 ? extent.y() : size) + 2 * margin;
    x0_ = centre.x() - 0.5 * width_;
    y0_ = -centre.y() - 0.5 * height_;
    width_px_ = options.width_px;
    height_px_ = std::max(1L, std::lround(options.width_px * height_ / width_));
  }
  std::string xy(const Eigen::Vector2d& p) const { return number(p.x()) + "," + number(-p.y()); }
  std::string x(const Eigen::Vector2d& p) const { return number(p.x()); }
  std::string y(const Eigen::Vector2d& p) const { return number(-p.y()); }
  //! A length in output pixels, in user units.
  std::string px(double pixels) const { return number(pixels * user_per_px()); }
  double user_per_px() const { return width_ / width_px_; }

  std::string header() const {
    return "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + std::to_string(width_px_) +
           "\" height=\"" + std::to_string(height_px_) + "\" viewBox=\"" + number(x0_) + " " + number(y0_) + " " +
           number(width_) + " " + number(height_) + "\">\n";
  }
  std::string background(const SvgColour& colour) const {
    return "  <rect x=\"" + number(x0_) + "\" y=\"" + number(y0_) + "\" width=\"" + number(width_) + "\" height=\"" +
           number(height_) + "\" fill=\"" + hex(colour) + "\"/>\n";
  }

 private:
  double x0_ = 0, y0_ = 0, width_ = 1, height_ = 1;
  int width_px_ = 1;
  long height_px_ = 1;
};

std::string render(const SvgPicture& picture, const SvgOptions& options, const std::string& prefix) {
  Checker checker(prefix);
  check_picture(picture, options, checker);
  const Canvas canvas(checker, options);
  std::string s = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + canvas.header();
  if (!picture.title.empty()) s += "  <title>" + escape_xml(picture.title) + "</title>\n";
  if (options.background) s += canvas.background(*options.background);

  for (const SvgTriangleLayer& layer : picture.triangle_layers) {
    s += "  <g fill=\"" + hex(layer.fill) + "\" fill-opacity=\"" + number(layer.fill_opacity) + "\"";
    if (layer.stroke)
      s += " stroke=\"" + hex(*layer.stroke) + "\" stroke-width=\"" + canvas.px(layer.stroke_width) +
           "\" stroke-linejoin=\"round\"";
    s += ">\n";
    for (std::size_t f = 0; f < layer.triangles.size(); ++f) {
      const Triangle& t = layer.triangles[f];
      s += "    <polygon points=\"";
      for (int k = 0; k < 3; ++k)
        s += (k ? " " : "") + canvas.xy(layer.points[static_cast<std::size_t>(t[static_cast<std::size_t>(k)])]);
      s += "\"";
      if (!layer.face_fills.empty()) s += " fill=\"" + hex(layer.face_fills[f]) + "\"";
      s += "/>\n";
    }
    s += "  </g>\n";
  }
  for (const SvgPolyline& line : picture.polylines) {
    s += line.closed ? "  <polygon fill=\"none\" points=\"" : "  <polyline fill=\"none\" points=\"";
    for (std::size_t i = 0; i < line.points.size(); ++i) s += (i ? " " : "") + canvas.xy(line.points[i]);
    s += "\" stroke=\"" + hex(line.colour) + "\" stroke-width=\"" + canvas.px(line.width) + "\" stroke-opacity=\"" +
         number(line.opacity) + "\" stroke-linejoin=\"round\" stroke-linecap=\"round\"/>\n";
  }
  for (const SvgMarkers& markers : picture.markers) {
    s += "  <g fill=\"" + hex(markers.colour) + "\">\n";
    for (const Eigen::Vector2d& p : markers.points)
      s += "    <circle cx=\"" + canvas.x(p) + "\" cy=\"" + canvas.y(p) + "\" r=\"" + canvas.px(markers.radius) + "\"/>\n";
    s += "  </g>\n";
  }
  // Text is set in pixel units under a scale: renderers (librsvg) drop glyphs whose font size
  // in user units is tiny, which it is for pictures of the unit disk.
  const double k = canvas.user_per_px();
  for (const SvgLabel& label : picture.labels)
    s += "  <text transform=\"scale(" + number(k) + ")\" x=\"" + number(label.position.x() / k) + "\" y=\"" +
         number(-label.position.y() / k) + "\" font-family=\"sans-serif\" font-size=\"" + number(label.font_size) +
         "\" fill=\"" + hex(label.colour) + "\">" + escape_xml(label.text) + "</text>\n";
  s += "</svg>\n";
  return s;
}

}  // namespace

bool SvgOptions::is_valid(std::string* why) const {
  std::string reason;
  if (width_px < 1 || width_px > 100000)
    reason = "width_px " + std::to_string(width_px) + " is outside [1, 100000]";
  else if (!(margin >= 0 && margin <= 10))
    reason = "margin " + number(margin) + " is outside [0, 10]";
  else if (background && !(background->allFinite() && background->minCoeff() >= 0 && background->maxCoeff() <= 1))
    reason = "background colour is outside [0,1]";
  if (why) *why = reason;
  return reason.empty();
}

std::string svg_picture_to_string(const SvgPicture& picture, const SvgOptions& options) {
  return render(picture, options, "svg picture: ");
}

void write_svg_picture(const std::filesystem::path& path, const SvgPicture& picture, const SvgOptions& options) {
  write_file_atomically(path, render(picture, options, path.string() + ": cannot write SVG: "));
}

}  // namespace msp

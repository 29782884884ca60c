#pragma once
//! A small SVG writer for 2D pictures (fundamental domains, their cuts and cones): layers of
//! filled triangles, polylines, point markers and text labels, in the plane's own
//! coordinates with the y axis up. The viewBox is fitted to the content plus a margin; line
//! widths, marker radii and font sizes are given in output pixels. Generic: no atlas types.
//!
//! Drawing order: triangle layers (in order), then polylines, then markers, then labels.
#include "msp/core/triangle_mesh.h"

#include <Eigen/Dense>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace msp {

using SvgColour = Eigen::Vector3d;  //!< RGB in [0,1], written as #rrggbb

//! Filled triangles over their own point list (e.g. one chart laid out in the plane).
struct SvgTriangleLayer {
  std::vector<Eigen::Vector2d> points;
  std::vector<Triangle> triangles;      //!< indices into points
  SvgColour fill{0.80, 0.85, 0.95};
  std::vector<SvgColour> face_fills;    //!< empty, or one fill per triangle (overrides fill)
  double fill_opacity = 1.0;            //!< in [0,1]
  std::optional<SvgColour> stroke;      //!< triangle edges; none when empty
  double stroke_width = 0.5;            //!< pixels, > 0
};

struct SvgPolyline {
  std::vector<Eigen::Vector2d> points;  //!< at least 2
  bool closed = false;                  //!< join the last point to the first (a polygon outline)
  SvgColour colour{0, 0, 0};
  double width = 1.5;                   //!< pixels, > 0
  double opacity = 1.0;                 //!< in [0,1]
};

//! Filled circles of one style at the given points (cones, vertices of interest).
struct SvgMarkers {
  std::vector<Eigen::Vector2d> points;
  SvgColour colour{0.8, 0.1, 0.1};
  double radius = 3.0;                  //!< pixels, > 0
};

struct SvgLabel {
  Eigen::Vector2d position{0, 0};       //!< anchor: start of the text's baseline
  std::string text;                     //!< UTF-8; XML-escaped on output
  SvgColour colour{0, 0, 0};
  double font_size = 12.0;              //!< pixels, > 0
};

struct SvgPicture {
  std::string title;                    //!< optional <title>
  std::vector<SvgTriangleLayer> triangle_layers;
  std::vector<SvgPolyline> polylines;
  std::vector<SvgMarkers> markers;
  std::vector<SvgLabel> labels;         //!< anchors count towards the viewBox, text extents do not
};

struct SvgOptions {
  int width_px = 800;                   //!< picture width in pixels (the height follows the aspect ratio)
  double margin = 0.05;                 //!< added on each side, as a fraction of the larger content extent
  std::optional<SvgColour> background;  //!< a filled rectangle behind everything; none: transparent

  //! \return true if usable; otherwise false with the reason in *why (when given).
  bool is_valid(std::string* why = nullptr) const;
};

//! The SVG document for `picture`. The viewBox is the bounding box of all points (triangle
//! layer points used by a triangle, polyline points, markers, label anchors) grown by the
//! margin; a zero extent becomes 1 unit. Markers and labels keep their pixel size.
//! \throw InvalidInput naming the element (non-finite coordinate, index out of range,
//!        colour outside [0,1], size mismatch, non-positive width), for an empty picture or
//!        for invalid options.
std::string svg_picture_to_string(const SvgPicture& picture, const SvgOptions& options = {});

//! Write svg_picture_to_string(picture, options) to `path` atomically; on InvalidInput
//! nothing is written. \throw InvalidInput as above; IOError naming the file.
void write_svg_picture(const std::filesystem::path& path, const SvgPicture& picture, const SvgOptions& options = {});

}  // namespace msp

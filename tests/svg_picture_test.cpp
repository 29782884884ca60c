// write_svg_picture: a disk's triangles, its boundary, markers and a label, with the y axis up
// and a viewBox fitted to the content; bad input is refused and nothing is written.
#include "msp/io/svg_picture.h"

#include "msp/core/errors.h"
#include "tests/test_support.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace msp {
namespace {

std::size_t count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + needle.size())) ++n;
  return n;
}

std::string read(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

//! The unit disk (3 rings, 12 segments) laid out in the plane, shifted to (10, 20).
SvgPicture make_picture() {
  const TriangleMesh disk = test::make_disk(3, 12);
  SvgPicture picture;
  picture.title = "disk <test> & co";
  SvgTriangleLayer layer;
  for (const Vec3& p : disk.points) layer.points.emplace_back(p.x() + 10, p.y() + 20);
  layer.triangles = disk.triangles;
  layer.stroke = SvgColour(0.2, 0.2, 0.2);
  picture.triangle_layers.push_back(layer);
  SvgTriangleLayer highlight;  // a second layer: the first ring, half transparent, per-face fills
  highlight.points = layer.points;
  for (int f = 0; f < 12; ++f) {
    highlight.triangles.push_back(disk.triangles[static_cast<std::size_t>(f)]);
    highlight.face_fills.emplace_back(f / 12.0, 0.5, 0.5);
  }
  highlight.fill_opacity = 0.5;
  picture.triangle_layers.push_back(highlight);
  SvgPolyline boundary;
  for (int i = 0; i < 12; ++i) boundary.points.push_back(layer.points[static_cast<std::size_t>(1 + 2 * 12 + i)]);
  boundary.closed = true;
  picture.polylines.push_back(boundary);
  SvgPolyline diameter;
  diameter.points = {{9, 20}, {11, 20}};
  picture.polylines.push_back(diameter);
  picture.markers.push_back(SvgMarkers{{{10, 20}, {10, 21}}, {1, 0, 0}, 4.0});
  picture.labels.push_back(SvgLabel{{10, 21}, "top", {0, 0, 0}, 14.0});
  return picture;
}

TEST(SvgPicture, WritesTheExpectedElements) {
  test::ScratchDir dir;
  SvgOptions options;
  options.width_px = 400;
  options.margin = 0.1;
  write_svg_picture(dir / "disk.svg", make_picture(), options);
  const std::string svg = read(dir / "disk.svg");
  ASSERT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_EQ(count(svg, "<svg "), 1u);
  EXPECT_EQ(count(svg, "</svg>"), 1u);
  EXPECT_NE(svg.find("xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
  // 12 + 2 * 2 * 12 = 60 disk triangles, 12 highlighted, 1 closed polyline drawn as a polygon.
  EXPECT_EQ(count(svg, "<polygon "), 60u + 12u + 1u);
  EXPECT_EQ(count(svg, "<polyline "), 1u);
  EXPECT_EQ(count(svg, "<circle "), 2u);
  EXPECT_EQ(count(svg, "<text "), 1u);
  EXPECT_NE(svg.find("<title>disk &lt;test&gt; &amp; co</title>"), std::string::npos);
  EXPECT_EQ(count(svg, "<"), count(svg, ">")) << "tags are balanced";

  // Content [9, 11] x [19, 21] plus 10% of 2 on each side; y flipped: top edge at -21.2.
  const std::size_t at = svg.find("viewBox=\"");
  ASSERT_NE(at, std::string::npos);
  std::istringstream box(svg.substr(at + 9, svg.find('"', at + 9) - at - 9));
  double x0, y0, w, h;
  box >> x0 >> y0 >> w >> h;
  EXPECT_NEAR(x0, 8.8, 1e-9);
  EXPECT_NEAR(y0, -21.2, 1e-9);
  EXPECT_NEAR(w, 2.4, 1e-9);
  EXPECT_NEAR(h, 2.4, 1e-9);
  EXPECT_NE(svg.find("width=\"400\" height=\"400\""), std::string::npos);
  // y up: the label at (10, 21) is drawn at SVG (10, -21), set in pixels under a scale of
  // 2.4/400 units per pixel; a 4 px marker radius is 4 * 2.4/400 units.
  EXPECT_NE(svg.find("<text transform=\"scale(0.006)\" x=\"1666.6667\" y=\"-3500\""), std::string::npos) << svg;
  EXPECT_NE(svg.find("font-size=\"14\""), std::string::npos);
  EXPECT_NE(svg.find("r=\"0.024\""), std::string::npos);
}

TEST(SvgPicture, HeightFollowsTheAspectRatioAndAPointIsCentred) {
  SvgPicture picture;
  picture.polylines.push_back(SvgPolyline{{{0, 0}, {4, 1}}});
  SvgOptions options;
  options.width_px = 800;
  options.margin = 0;
  EXPECT_NE(svg_picture_to_string(picture, options).find("width=\"800\" height=\"200\""), std::string::npos);

  SvgPicture point;
  point.markers.push_back(SvgMarkers{{{3, 4}}});
  EXPECT_NE(svg_picture_to_string(point, options).find("viewBox=\"2.5 -4.5 1 1\""), std::string::npos);
}

TEST(SvgPicture, RefusesBadInputAndWritesNothing) {
  test::ScratchDir dir;
  auto expect_refused = [&](const SvgPicture& picture, const std::string& needle, const SvgOptions& options = {}) {
    try {
      write_svg_picture(dir / "bad.svg", picture, options);
      ADD_FAILURE() << "no exception for " << needle;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.svg"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(std::filesystem::is_empty(dir.path())) << needle;
  };
  SvgPicture picture = make_picture();
  picture.triangle_layers[0].points[5].x() = std::nan("");
  expect_refused(picture, "triangle layer 0: point 5 is (nan");

  picture = make_picture();
  picture.polylines[1].points[1].y() = std::numeric_limits<double>::infinity();
  expect_refused(picture, "polyline 1: point 1");

  picture = make_picture();
  picture.triangle_layers[1].triangles[0][2] = 99;
  expect_refused(picture, "triangle layer 1: triangle 0 has point index 99");

  picture = make_picture();
  picture.triangle_layers[1].face_fills.pop_back();
  expect_refused(picture, "face_fills has 11 entries for 12 triangles");

  picture = make_picture();
  picture.markers[0].colour = {0, 0, -0.1};
  expect_refused(picture, "markers 0: colour");

  picture = make_picture();
  picture.labels[0].font_size = 0;
  expect_refused(picture, "label 0: font size");

  expect_refused(SvgPicture{}, "the picture is empty");
  SvgOptions options;
  options.width_px = 0;
  expect_refused(make_picture(), "width_px 0", options);
}

}  // namespace
}  // namespace msp

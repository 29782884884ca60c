// Cone files: the format, multiples of pi, and clear errors.
#include "msp/io/cone_file.h"
#include "msp/core/errors.h"
#include "tests/test_support.h"

#include <gtest/gtest.h>

#include <numbers>

namespace msp {
namespace {

TEST(ConeFile, ReadsRadiansAndMultiplesOfPi) {
  test::ScratchDir dir;
  test::write_text(dir / "c.txt", "# two cones\n3 -4pi\n\n7 1.5  # radians\n9 -2*pi\n10 pi\n");
  const auto c = read_cone_file((dir / "c.txt").string());
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[0].vertex, 3);
  EXPECT_DOUBLE_EQ(c[0].curvature, -4 * std::numbers::pi);
  EXPECT_DOUBLE_EQ(c[1].curvature, 1.5);
  EXPECT_EQ(c[1].line, 4);
  EXPECT_DOUBLE_EQ(c[2].curvature, -2 * std::numbers::pi);
  EXPECT_DOUBLE_EQ(c[3].curvature, std::numbers::pi);
}

TEST(ConeFile, ErrorsNameFileAndLine) {
  test::ScratchDir dir;
  const std::vector<std::pair<std::string, std::string>> cases{
      {"3 -4pi\nx 1\n", "line 2"}, {"3\n", "not two fields"},      {"3 1 2\n", "not two fields"},
      {"-1 1\n", "non-negative"},  {"3 abc\n", "not a number"},    {"3 1\n3 2\n", "given twice"},
      {"# nothing\n", "no cone"},  {"3 nan\n", "not finite"}};
  for (const auto& [text, fragment] : cases) {
    test::write_text(dir / "c.txt", text);
    try {
      read_cone_file((dir / "c.txt").string());
      ADD_FAILURE() << text;
    } catch (const IOError& e) {
      EXPECT_NE(std::string(e.what()).find("c.txt"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << text << " -> " << e.what();
    }
  }
  EXPECT_THROW(read_cone_file((dir / "none.txt").string()), IOError);
}

}  // namespace
}  // namespace msp

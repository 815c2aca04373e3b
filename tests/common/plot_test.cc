#include "tools/common/plot.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "tests/support/test_support.h"

namespace vigil::plot {
namespace {

Figure TwoPanels() {
  Figure fig("test");
  Panel& a = fig.AddPanel({"slack", "t", "x"});
  a.series.push_back({"obj 1", Style::kSteps, {0, 1, 2}, {3, 2, 3}});
  Panel& b = fig.AddPanel({"map", "x", "y"});
  b.equal_axes = true;
  Series labels{"", Style::kLabels, {0, 1}, {0, 1}};
  labels.labels = {"a", "b\"quoted\""};
  b.series.push_back(labels);
  b.series.push_back({"empty", Style::kPoints, {}, {}});
  return fig;
}

TEST(Plot, WritesPngAndSvg) {
  test::ScratchDir dir;
  const Figure fig = TwoPanels();
  fig.Save(dir.File("f.png"));
  fig.Save(dir.File("f.svg"));
  const std::string png = test::ReadTextFile(dir.File("f.png"));
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_NE(test::ReadTextFile(dir.File("f.svg")).find("<svg"), std::string::npos);
  // Only the two outputs remain: the script and temporary image are gone.
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) n += e.is_regular_file();
  EXPECT_EQ(n, 2);
}

TEST(Plot, RejectsUnknownExtension) {
  test::ScratchDir dir;
  EXPECT_THROW(TwoPanels().Save(dir.File("f.gif")), std::runtime_error);
}

}  // namespace
}  // namespace vigil::plot

#include "awefarm/plot/figure.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>

#include "png_size.hpp"
#include "temp_dir.hpp"

namespace awefarm::plot {
namespace {

using awefarm::testing::png_size;

TEST(Figure, WritesSvgPngPdfOfTheRequestedSize) {
  const auto dir = awefarm::testing::temp_dir("awefarm_figure_test");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  Figure fig(kTextWidthIn, 3.0, 1, 2);
  auto& a = fig.panel(0, 0);
  a.set_limits(-1, 1, -1, 1, true);
  a.set_labels("x [m]", "y [m]", "circle");
  a.ellipse(0, 0, 0.8, 0.4, 30, colors::kBlue);
  a.arrow(-0.9, -0.9, 0.5, -0.9, colors::kRed);
  a.text(0, 0.9, "label");
  auto& b = fig.panel(0, 1);
  b.set_limits(0, 10, 0, 100);
  std::vector<double> x, y;
  for (int i = 0; i <= 10; ++i) {
    x.push_back(i);
    y.push_back(i * i);
  }
  b.line(x, y, colors::kOrange, 2.0, LineStyle::kSolid, "x^2");
  b.markers(x, y, colors::kGreen, "samples");
  const auto files = fig.save(dir / "test");
  ASSERT_EQ(files.size(), 3u);
  for (const auto& f : files) EXPECT_GT(std::filesystem::file_size(f), 500u) << f;
  const auto [w, h] = png_size(dir / "test.png");
  // kPngDpi pixels per inch of the print size.
  EXPECT_EQ(w, 2160u);
  EXPECT_EQ(h, 900u);
  std::ifstream svg(dir / "test.svg");
  std::string head((std::istreambuf_iterator<char>(svg)), {});
  EXPECT_NE(head.find("<svg"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace awefarm::plot

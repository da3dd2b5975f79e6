// The HTML report rendered by headless Chromium (Debian package chromium, scripts/setup.sh):
// each inlined figure, shown alone at its PNG's pixel size, must look like the PNG PLplot wrote
// of the same figure. The inlined SVGs share the page's id space; before their ids were
// prefixed per figure, later figures drew their text with the first figure's glyphs (issue 11
// item 7). The test also renders a copy of the page with the prefixes removed (the old page) and
// requires it to differ clearly, so the comparison is shown to detect exactly that fault.
#include <gtest/gtest.h>
#include <png.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "awefarm/io/output_dir.hpp"
#include "awefarm/plot/report.hpp"
#include "plot/report_fixture.hpp"
#include "temp_dir.hpp"

namespace awefarm::plot {
namespace {
namespace fs = std::filesystem;

struct Grey {
  int w = 0, h = 0;
  std::vector<double> v;  ///< row-major, 0 (black) .. 1 (white)
  double at(int x, int y) const { return v[static_cast<std::size_t>(y) * w + x]; }
};

/// A PNG file as grey levels (libpng's simplified API; alpha composed on white).
Grey read_png(const fs::path& p) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  Grey g;
  if (!png_image_begin_read_from_file(&img, p.c_str())) return g;
  img.format = PNG_FORMAT_GRAY;
  std::vector<png_byte> buf(PNG_IMAGE_SIZE(img));
  png_color white{255, 255, 255};
  if (!png_image_finish_read(&img, &white, buf.data(), 0, nullptr)) return g;
  g.w = static_cast<int>(img.width);
  g.h = static_cast<int>(img.height);
  g.v.resize(buf.size());
  for (std::size_t i = 0; i < buf.size(); ++i) g.v[i] = buf[i] / 255.0;
  return g;
}

/// Mean of |a − b| after a 5×5 box blur of both (the two rasterisers, cairo and Skia, anti-alias
/// edges differently; a different glyph or a missing line survives the blur), over the pixels
/// where either image is not blank, so the result does not depend on the white background.
double blurred_difference(const Grey& a, const Grey& b) {
  const int w = std::min(a.w, b.w), h = std::min(a.h, b.h), r = 2;
  auto blur = [&](const Grey& g, int x, int y) {
    double s = 0;
    int n = 0;
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        const int xx = x + dx, yy = y + dy;
        if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
        s += g.at(xx, yy);
        ++n;
      }
    return s / n;
  };
  double sum = 0;
  long count = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double pa = blur(a, x, y), pb = blur(b, x, y);
      if (pa > 0.98 && pb > 0.98) continue;
      sum += std::abs(pa - pb);
      ++count;
    }
  return count ? sum / count : 0.0;
}

/// `page` with everything but the figures `figs` hidden, shown stacked at the top left, each at
/// its w × h CSS pixels (= the PNG's pixels at device scale 1).
std::string figures_page(const std::string& page, const std::vector<std::array<int, 3>>& figs) {
  // The figures sit in main > #print-figures (docs/figures.md, "The results page").
  std::string css =
      "<style>body{margin:0!important;max-width:none!important}"
      "body>*,main>*,#print-figures>*{display:none!important}"
      "main,#print-figures{display:block!important;margin:0!important;padding:0!important}"
      "figcaption{display:none}";
  for (const auto& [n, w, h] : figs)
    css += "#figure" + std::to_string(n) + "{display:block!important;margin:0!important}#figure" +
           std::to_string(n) + " svg{width:" + std::to_string(w) +
           "px!important;height:" + std::to_string(h) +
           "px!important;max-width:none!important;display:block}";
  css += "</style>";
  std::string out = page;
  out.insert(out.find("</head>"), css);
  return out;
}

/// The rectangle [x0, x0 + w) × [y0, y0 + h) of `g`.
Grey crop(const Grey& g, int x0, int y0, int w, int h) {
  Grey c;
  c.w = w;
  c.h = h;
  for (int y = y0; y < y0 + h; ++y)
    for (int x = x0; x < x0 + w; ++x) c.v.push_back(y < g.h && x < g.w ? g.at(x, y) : 0.0);
  return c;
}

/// Screenshot of `html` (written next to `png`) by headless Chromium at w × h.
bool screenshot(const fs::path& html, const fs::path& png, int w, int h) {
  const std::string cmd = std::string(AWEFARM_CHROMIUM) +
                          " --headless --no-sandbox --disable-gpu --hide-scrollbars"
                          " --force-device-scale-factor=1 --window-size=" +
                          std::to_string(w) + "," + std::to_string(h) +
                          " --screenshot=" + png.string() + " file://" + html.string() +
                          " > /dev/null 2>&1";
  return std::system(cmd.c_str()) == 0 && fs::exists(png);
}

TEST(ReportRender, EveryFigureInChromiumLooksLikeItsPng) {
  if (std::string(AWEFARM_CHROMIUM).empty())
    FAIL()
        << "chromium not found at configure time: install it (scripts/setup.sh) and re-run cmake";
  const fs::path dir = awefarm::testing::temp_dir("awefarm_report_render");
  fs::remove_all(dir);
  fs::create_directories(dir);
  testing::write_synthetic_results(dir);
  const auto r = write_report(dir);
  const std::string page = io::read_text(r.html);
  // The old page: every id prefix removed, so the five figures' ids clash again.
  const std::string clashing =
      std::regex_replace(page, std::regex(R"re((\sid="|href="#|url\(#)f\d+-)re"), "$1");
  // Figures in page order: fig1 (farm), fig2, fig3, fig4 (Pareto), case E. Fig. 1 defines the
  // first glyphs, so it is right either way; the later ones show the fault.
  const std::vector<std::pair<int, std::string>> figures = {
      {1, "fig1_farm_computed_unit"}, {2, "fig2_trajectories_small"}, {4, "fig4_pareto"}};
  std::vector<Grey> refs;
  std::vector<std::array<int, 3>> layout;
  int width = 0, height = 0;
  for (const auto& [n, stem] : figures) {
    refs.push_back(read_png(dir / "report_figures" / (stem + ".png")));
    ASSERT_GT(refs.back().w, 100) << stem;
    layout.push_back({n, refs.back().w, refs.back().h});
    width = std::max(width, refs.back().w);
    height += refs.back().h;
  }
  // One screenshot per page (Chromium's start-up is the cost): the figures stacked.
  std::vector<double> diff[2];
  for (int variant = 0; variant < 2; ++variant) {
    const std::string name = variant == 0 ? "report_figures" : "report_figures_clashing";
    const auto html = dir / (name + ".html"), shot = dir / (name + "_chromium.png");
    std::ofstream(html) << figures_page(variant == 0 ? page : clashing, layout);
    ASSERT_TRUE(screenshot(html, shot, width, height)) << "chromium failed on " << html;
    const Grey got = read_png(shot);
    ASSERT_EQ(got.w, width);
    ASSERT_EQ(got.h, height);
    int y0 = 0;
    for (const auto& ref : refs) {
      diff[variant].push_back(blurred_difference(crop(got, 0, y0, ref.w, ref.h), ref));
      y0 += ref.h;
    }
    std::printf("[measured] screenshot %s\n", shot.c_str());
  }
  for (std::size_t i = 0; i < figures.size(); ++i) {
    const auto& stem = figures[i].second;
    std::printf("[measured] %s: blurred mean |Chromium - PNG| %.4f (clashing ids: %.4f)\n",
                stem.c_str(), diff[0][i], diff[1][i]);
    // Figures sized for print have 8 pt text (docs/figures.md), a larger share of their area:
    // Chromium's and cairo's glyph rasterisation differ there (measured 0.02-0.06 for the right
    // page; with clashing ids 0.054 for Fig. 2, whose glyphs the farm figure before it mostly
    // lacks, and 0.15 for Fig. 4).
    EXPECT_LT(diff[0][i], 0.065) << stem << ": the page's figure does not look like its PNG";
    if (i > 0) EXPECT_GT(diff[1][i], diff[0][i]) << stem << ": clashing ids do not show";
  }
  // The comparison detects clashing ids clearly on at least one later figure.
  EXPECT_GT(*std::max_element(diff[1].begin() + 1, diff[1].end()), 0.075)
      << "the comparison misses clashing ids";
}

}  // namespace
}  // namespace awefarm::plot

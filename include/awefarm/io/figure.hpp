#pragma once
/// @file figure.hpp
/// A retained-mode description of a multi-panel figure, rendered by PLplot (cairo drivers) to
/// SVG, PNG and PDF. Study and CLI code build a Figure; only src/io/figure.cpp sees PLplot.

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace awefarm::io {

struct Color {
  int r = 0, g = 0, b = 0;
  double alpha = 1.0;
};
namespace colors {
inline constexpr Color kBlack{0, 0, 0}, kGrey{140, 140, 140}, kLightGrey{215, 215, 215},
    kBlue{31, 119, 180}, kOrange{255, 127, 14}, kGreen{44, 160, 44}, kRed{214, 39, 40},
    kPurple{148, 103, 189}, kSky{160, 200, 235};
}

enum class LineStyle { kSolid, kDashed, kDotted };

/// One plotting area with data coordinates, axes and primitives.
class Panel {
 public:
  void set_limits(double xmin, double xmax, double ymin, double ymax, bool equal_aspect = false);
  void set_labels(std::string x, std::string y, std::string title);
  void line(std::vector<double> x, std::vector<double> y, Color c = colors::kBlack,
            double width = 1.0, LineStyle style = LineStyle::kSolid, std::string legend = {});
  void polygon(std::vector<double> x, std::vector<double> y, Color fill);
  /// Ellipse centred at (x, y) with semi-axes a (along the rotated x-axis) and b, rotated by
  /// `rotation_deg`; outline only unless `filled`.
  void ellipse(double x, double y, double a, double b, double rotation_deg, Color c,
               bool filled = false, double width = 1.0);
  void markers(std::vector<double> x, std::vector<double> y, Color c, std::string legend = {});
  void arrow(double x0, double y0, double x1, double y1, Color c = colors::kBlack,
             double width = 1.5);
  /// Text at (x, y) in data coordinates; `just` 0 = left, 0.5 = centre, 1 = right.
  void text(double x, double y, std::string s, Color c = colors::kBlack, double just = 0.5);

  // Read access for the renderer and for tests.
  struct Prim {
    enum Kind { kLine, kPolygon, kEllipse, kMarkers, kArrow, kText } kind;
    std::vector<double> x, y;
    Color color;
    double width = 1.0;
    LineStyle style = LineStyle::kSolid;
    double a = 0, b = 0, rotation = 0, just = 0.5;
    bool filled = false;
    std::string text, legend;
  };
  const std::vector<Prim>& prims() const { return prims_; }
  double xmin_ = 0, xmax_ = 1, ymin_ = 0, ymax_ = 1;
  bool equal_aspect_ = false;
  std::string xlabel_, ylabel_, title_;

 private:
  std::vector<Prim> prims_;
};

/// Where the renderer put one panel's parts, in subpage-normalised coordinates ([0, 1]² is the
/// panel's share of the figure): boxes are {x0, x1, y0, y1}.
struct PanelLayout {
  std::array<double, 4> data{};    ///< the data box (axes frame; ticks inside, labels outside)
  std::array<double, 4> legend{};  ///< the legend's box as drawn (all 0 without a legend)
  int legend_entries = 0, legend_rows = 0, legend_columns = 0;
  double x_tick = 0, y_tick = 0;  ///< tick spacing chosen so that no two labels collide [data]
};
/// What the layout needs of the renderer: PLplot's standard viewport (plvsta) in subpage-
/// normalised coordinates, the subpage size and the character height [mm].
struct LayoutMetrics {
  std::array<double, 4> vsta{0.1, 0.9, 0.1, 0.9};
  double width_mm = 100, height_mm = 100, char_mm = 3;
};
/// The layout of `panel`: the legend gets a band above the data box (so it never covers data,
/// ticks or tick labels), an equal-aspect box is fitted into the rest, and the tick steps leave
/// room for every label (estimated from the character height).
PanelLayout compute_layout(const Panel& panel, const LayoutMetrics& metrics);
/// The smallest step 1, 2 or 5 × 10^k with at most `max_labels` labels over `range`.
double nice_tick_step(double range, int max_labels);

/// Character scale passed to plschr before plinit. (PLplot 5.15's plinit resets the character
/// height to its subpage default, so this has no effect today; scaling after plinit shrinks
/// the data boxes of many-row figures too much. Column-width legibility is still open.)
inline constexpr double kCharScale = 1.0;

enum class ImageFormat { kSvg, kPng, kPdf };
std::string extension(ImageFormat f);

/// A figure of rows × cols panels, `width` × `height` pixels (PNG) / points (SVG, PDF).
class Figure {
 public:
  Figure(int width, int height, int rows = 1, int cols = 1);
  Panel& panel(int row, int col);
  int width() const { return width_; }
  int height() const { return height_; }

  /// Writes `<stem>.svg`, `.png`, `.pdf` (as requested); returns the written paths.
  /// Rendering is serialised (PLplot keeps global state).
  std::vector<std::filesystem::path> save(const std::filesystem::path& stem,
                                          const std::vector<ImageFormat>& formats = {
                                              ImageFormat::kSvg, ImageFormat::kPng,
                                              ImageFormat::kPdf}) const;
  /// The layout of every panel (row-major) as the last save() drew it.
  const std::vector<PanelLayout>& layouts() const { return layouts_; }

 private:
  int width_, height_, rows_, cols_;
  std::vector<Panel> panels_;
  mutable std::vector<PanelLayout> layouts_;
};

}  // namespace awefarm::io

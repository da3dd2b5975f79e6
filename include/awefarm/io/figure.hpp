#pragma once
/// @file figure.hpp
/// A retained-mode description of a multi-panel figure, rendered by PLplot (cairo drivers) to
/// SVG, PNG and PDF. Study and CLI code build a Figure; only src/io/figure.cpp sees PLplot.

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
  std::vector<std::filesystem::path> save(
      const std::filesystem::path& stem,
      const std::vector<ImageFormat>& formats = {ImageFormat::kSvg, ImageFormat::kPng,
                                                 ImageFormat::kPdf}) const;

 private:
  int width_, height_, rows_, cols_;
  std::vector<Panel> panels_;
};

}  // namespace awefarm::io

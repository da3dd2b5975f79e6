#pragma once
/// @file figure.hpp
/// A retained-mode description of a multi-panel figure, rendered by PLplot (cairo drivers) to
/// SVG, PNG and PDF. The plot layer's figures and the study driver build Figures; only
/// src/plot/figure.cpp sees PLplot.

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace awefarm::plot {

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
  /// Equal data units on both axes by widening the limits (about their centre) to the box the
  /// layout gives the panel, instead of shrinking the box to the limits: the panels of a row
  /// keep equal heights. The drawn limits are the layout's `limits`.
  void fill_box() { fill_box_ = true; }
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
  /// Without numbers on the x axis (the ticks stay): for stacked panels sharing one time axis,
  /// labelled on the bottom panel only.
  void hide_x_tick_labels() { x_tick_labels_ = false; }
  /// No frame, ticks or tick labels (a projection whose plane coordinates are no axes).
  void hide_axes() { axes_ = false; }
  /// A small panel drawn over this one's data box at `box` = {x0, x1, y0, y1} (fractions of the
  /// data box), on white, framed, without tick labels; an equal-aspect inset shrinks towards the
  /// box's corner nearest the data box's. The reference is valid until the next inset().
  Panel& inset(std::array<double, 4> box);
  const std::vector<std::pair<std::array<double, 4>, Panel>>& insets() const { return insets_; }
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
  bool equal_aspect_ = false, fill_box_ = false, x_tick_labels_ = true, axes_ = true;
  std::string xlabel_, ylabel_, title_;

 private:
  std::vector<Prim> prims_;
  std::vector<std::pair<std::array<double, 4>, Panel>> insets_;
};

/// Where the renderer put one panel's parts, in subpage-normalised coordinates ([0, 1]² is the
/// panel's share of the figure): boxes are {x0, x1, y0, y1}.
struct PanelLayout {
  std::array<double, 4> data{};       ///< the data box (axes frame; ticks inside, labels outside)
  std::array<double, 4> legend{};     ///< the legend's box as drawn (all 0 without a legend)
  std::array<double, 4> data_page{};  ///< the data box in figure-normalised coordinates
  std::array<double, 4> limits{};     ///< the drawn data limits {xmin, xmax, ymin, ymax}
  /// The margins around the data box [mm]: left, right, bottom, top (title and legend band).
  std::array<double, 4> margins_mm{};
  int legend_entries = 0, legend_rows = 0, legend_columns = 0;
  double legend_estimate_mm = 0;  ///< the legend's width estimated from its text [mm]
  double legend_band_mm = 0;      ///< the band above the data box kept for the legend [mm]
  /// Everything of the panel's height that is not data box (margins and legend band) [mm]
  /// before an equal-aspect box is fitted: the same for any subpage height.
  double frame_height_mm = 0;
  double x_tick = 0, y_tick = 0;  ///< tick spacing chosen so that no two labels collide [data]
  /// Where the title reaches, estimated (kCharAspect per character), centred on the data box
  /// ({x0, x1}; inside the panel's share when within [0, 1]; {0, 0} without a title).
  std::array<double, 2> title_span{};
  double y_label_disp = 0;  ///< the y-axis label's centre left of the data box [char heights]
};
/// What the layout needs of the renderer: the standard viewport (the subpage less the margins
/// for tick labels, axis labels and title) in subpage-normalised coordinates, the subpage size
/// and the character height [mm].
struct LayoutMetrics {
  std::array<double, 4> vsta{0.1, 0.9, 0.1, 0.9};
  double width_mm = 100, height_mm = 100, char_mm = 3;
};
/// The layout of `panel`: the legend gets a band above the data box (so it never covers data,
/// ticks or tick labels), an equal-aspect box is fitted into the rest, and the tick steps leave
/// room for every label (estimated from the character height).
PanelLayout compute_layout(const Panel& panel, const LayoutMetrics& metrics);
/// The layout of `panel` in a subpage of `width_mm` × `height_mm` with characters `char_mm`
/// high: margins sized to the panel's own tick labels, axis labels and title (in character
/// heights, not PLplot's fixed plvsta margins of 13 × 10 characters), then compute_layout.
/// With `margins_mm` ({left, right, bottom, top} [mm], each at least the panel's own, as
/// margins_mm of its layout), the data box has exactly those margins (an equal-aspect box not
/// filling its box: at most) and the y label sits at the left margin's edge: the figure gives
/// the panels of a column the same left and right and those of a row the same bottom and top.
PanelLayout fit_layout(const Panel& panel, double width_mm, double height_mm, double char_mm,
                       const std::array<double, 4>* margins_mm = nullptr);
/// The smallest step 1, 2 or 5 × 10^k with at most `max_labels` labels over `range`.
double nice_tick_step(double range, int max_labels);

/// Print geometry (docs/figures.md). A figure is laid out for a physical size, one column
/// (kColumnWidthIn) or the full text width (kTextWidthIn) of a two-column paper, and its text is
/// kFontPt high when printed at that size: SVG and PDF pages are that size in points, PNGs have
/// kPngDpi pixels per inch of it. Stacked panels make a taller figure, never smaller text.
inline constexpr double kColumnWidthIn = 3.5, kTextWidthIn = 7.2;
inline constexpr double kFontPt = 8.0;    ///< text (tick labels, axis labels, titles, legends)
inline constexpr double kPngDpi = 300.0;  ///< PNG pixels per inch at the nominal size

enum class ImageFormat { kSvg, kPng, kPdf };
std::string extension(ImageFormat f);

/// A figure of rows × cols panels printed `width_in` × `height_in` inches (at most, for
/// equal-aspect panels: see height_in()).
class Figure {
 public:
  Figure(double width_in, double height_in, int rows = 1, int cols = 1);
  Panel& panel(int row, int col);
  double width_in() const { return width_in_; }
  /// The height: as constructed, or less if every panel has equal axes (their boxes are as wide
  /// as the width allows): then as high as the tallest panel of each row needs.
  double height_in() const;
  int rows() const { return rows_; }
  /// Relative column widths (default equal), e.g. proportional to the data widths of
  /// equal-aspect panels of a row so that their boxes are equally high and leave no gap.
  void set_column_weights(std::vector<double> weights);
  int cols() const { return cols_; }
  /// The page in device units of `format`: points (PDF), pixels (PNG), or the SVG's drawing
  /// units (4 per point; the file's width and height say the size in points).
  std::array<int, 2> page_size(ImageFormat format) const;

  /// Writes `<stem>.svg`, `.png`, `.pdf` (as requested); returns the written paths.
  /// Rendering is serialised (PLplot keeps global state).
  std::vector<std::filesystem::path> save(const std::filesystem::path& stem,
                                          const std::vector<ImageFormat>& formats = {
                                              ImageFormat::kSvg, ImageFormat::kPng,
                                              ImageFormat::kPdf}) const;
  /// The layout of every panel (row-major) as the last save() drew it.
  const std::vector<PanelLayout>& layouts() const { return layouts_; }
  /// The font size (em) PLplot's character height gives in the cairo drivers, and the page
  /// width, as the last save() drew them, in the device units of its last format: their ratio
  /// is the text size per figure width.
  double rendered_font_size() const { return rendered_em_; }
  double rendered_page_width() const { return rendered_width_; }

 private:
  void render(const std::filesystem::path& file, ImageFormat format) const;
  double width_in_, height_in_;
  int rows_, cols_;
  std::vector<Panel> panels_;
  std::vector<double> col_x_;  ///< column edges, normalised [0, 1], cols + 1 entries
  mutable std::vector<PanelLayout> layouts_;
  mutable double rendered_em_ = 0, rendered_width_ = 0;
};

}  // namespace awefarm::plot

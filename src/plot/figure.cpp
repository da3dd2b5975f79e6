#include "awefarm/plot/figure.hpp"

#include <plplot/plstream.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <numbers>

#include "awefarm/core/error.hpp"
#include "awefarm/io/atomic_file.hpp"

namespace awefarm::plot {

namespace {
Panel::Prim make_prim(Panel::Prim::Kind kind, std::vector<double> x, std::vector<double> y,
                      Color c) {
  Panel::Prim p{};
  p.kind = kind;
  p.x = std::move(x);
  p.y = std::move(y);
  p.color = c;
  return p;
}
}  // namespace

void Panel::set_limits(double xmin, double xmax, double ymin, double ymax, bool equal_aspect) {
  AWEFARM_DEMAND(xmax > xmin && ymax > ymin);
  xmin_ = xmin;
  xmax_ = xmax;
  ymin_ = ymin;
  ymax_ = ymax;
  equal_aspect_ = equal_aspect;
}
void Panel::set_labels(std::string x, std::string y, std::string title) {
  xlabel_ = std::move(x);
  ylabel_ = std::move(y);
  title_ = std::move(title);
}
void Panel::line(std::vector<double> x, std::vector<double> y, Color c, double width,
                 LineStyle style, std::string legend) {
  AWEFARM_DEMAND(x.size() == y.size());
  Prim p = make_prim(Prim::kLine, std::move(x), std::move(y), c);
  p.width = width;
  p.style = style;
  p.legend = std::move(legend);
  prims_.push_back(std::move(p));
}
void Panel::polygon(std::vector<double> x, std::vector<double> y, Color fill) {
  AWEFARM_DEMAND(x.size() == y.size());
  prims_.push_back(make_prim(Prim::kPolygon, std::move(x), std::move(y), fill));
}
void Panel::ellipse(double x, double y, double a, double b, double rotation_deg, Color c,
                    bool filled, double width) {
  Prim p = make_prim(Prim::kEllipse, {x}, {y}, c);
  p.a = a;
  p.b = b;
  p.rotation = rotation_deg;
  p.filled = filled;
  p.width = width;
  prims_.push_back(std::move(p));
}
void Panel::markers(std::vector<double> x, std::vector<double> y, Color c, std::string legend) {
  AWEFARM_DEMAND(x.size() == y.size());
  Prim p = make_prim(Prim::kMarkers, std::move(x), std::move(y), c);
  p.legend = std::move(legend);
  prims_.push_back(std::move(p));
}
void Panel::arrow(double x0, double y0, double x1, double y1, Color c, double width) {
  Prim p = make_prim(Prim::kArrow, {x0, x1}, {y0, y1}, c);
  p.width = width;
  prims_.push_back(std::move(p));
}
void Panel::text(double x, double y, std::string s, Color c, double just) {
  Prim p = make_prim(Prim::kText, {x}, {y}, c);
  p.text = std::move(s);
  p.just = just;
  prims_.push_back(std::move(p));
}

Panel& Panel::inset(std::array<double, 4> box) {
  AWEFARM_DEMAND(box[0] >= 0 && box[0] < box[1] && box[1] <= 1 && box[2] >= 0 && box[2] < box[3] &&
                 box[3] <= 1);
  insets_.emplace_back(box, Panel{});
  return insets_.back().second;
}

std::string extension(ImageFormat f) {
  switch (f) {
    case ImageFormat::kSvg:
      return "svg";
    case ImageFormat::kPng:
      return "png";
    case ImageFormat::kPdf:
      return "pdf";
  }
  throw InternalError("unknown ImageFormat");
}

Figure::Figure(double width_in, double height_in, int rows, int cols)
    : width_in_(width_in), height_in_(height_in), rows_(rows), cols_(cols), panels_(rows * cols) {
  AWEFARM_DEMAND(width_in > 0 && height_in > 0 && width_in < 100 && height_in < 100 && rows > 0 &&
                 cols > 0);
  set_column_weights(std::vector<double>(cols, 1.0));
}

void Figure::set_column_weights(std::vector<double> weights) {
  AWEFARM_DEMAND(static_cast<int>(weights.size()) == cols_);
  double sum = 0;
  for (double w : weights) {
    AWEFARM_DEMAND(w > 0);
    sum += w;
  }
  col_x_ = {0.0};
  for (double w : weights) col_x_.push_back(col_x_.back() + w / sum);
  col_x_.back() = 1.0;
}

namespace {
/// Device units per point of the nominal print size: PLplot's cairo drivers draw at 72 device
/// units per inch (points for SVG and PDF, pixels for PNG), so a PNG of kPngDpi pixels per inch
/// is drawn kPngDpi / 72 times larger and every length in it scales with the page.
/// SVGs are drawn kSvgUnitsPerPt times larger too and their root's width and height then say the
/// nominal size (the viewBox keeps the drawing units): Pango rounds glyph positions to whole
/// device units, which at 8 pt text in points would make the letter spacing visibly uneven.
/// (PDF pages stay in points, so a PDF is the nominal size as written: its glyph positions are
/// rounded to 1 pt.)
constexpr double kSvgUnitsPerPt = 4.0;
double units_per_pt(ImageFormat f) {
  return f == ImageFormat::kPng ? kPngDpi / 72.0 : f == ImageFormat::kSvg ? kSvgUnitsPerPt : 1.0;
}

/// Sets the root's width and height of the SVG at `path` to `w` × `h` pt (the viewBox stays).
void set_svg_size(const std::filesystem::path& path, int w, int h) {
  std::string s;
  {
    std::FILE* fp = std::fopen(path.c_str(), "rb");
    if (!fp) return;  // complete_image reports it
    char buf[65536];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, fp)) > 0;) s.append(buf, n);
    std::fclose(fp);
  }
  const auto root = s.find("<svg");
  const auto end = root == std::string::npos ? root : s.find('>', root);
  if (end == std::string::npos) return;
  std::string tag = s.substr(root, end - root);
  for (const auto& [key, v] : {std::pair<std::string, int>{" width=\"", w}, {" height=\"", h}}) {
    const auto a = tag.find(key);
    if (a == std::string::npos) return;
    const auto b = tag.find('"', a + key.size());
    tag.replace(a + key.size(), b - a - key.size(), std::to_string(v) + "pt");
  }
  s.replace(root, end - root, tag);
  std::FILE* fp = std::fopen(path.c_str(), "wb");
  if (!fp) return;
  std::fwrite(s.data(), 1, s.size(), fp);
  std::fclose(fp);  // a short write leaves an incomplete file, which complete_image refuses
}
/// PLplot's cairo drivers: 72 device units per inch, so 72 / 25.4 per PLplot millimetre.
constexpr double kUnitsPerMm = 72.0 / 25.4;
/// Line widths of Panel primitives are in units of kLinePt points at the nominal size (1.6 for
/// a data line is 0.8 pt, the axes' 1.0 is 0.5 pt).
constexpr double kLinePt = 0.5;
/// Tick lengths and marker size at the nominal size [pt].
constexpr double kMajorTickPt = 3.0, kMinorTickPt = 1.5, kMarkerPt = 4.0;
}  // namespace

Panel& Figure::panel(int row, int col) {
  AWEFARM_DEMAND(row >= 0 && row < rows_ && col >= 0 && col < cols_);
  return panels_[row * cols_ + col];
}

namespace {

std::mutex plplot_mutex;  // PLplot keeps process-global state

const char* device(ImageFormat f) {
  switch (f) {
    case ImageFormat::kSvg:
      return "svgcairo";
    case ImageFormat::kPng:
      return "pngcairo";
    case ImageFormat::kPdf:
      return "pdfcairo";
  }
  return "";
}

// Colour-map-0 slot used for every primitive: set the slot, then select it.
void use_color(plstream& pls, Color c) {
  pls.scol0a(15, c.r, c.g, c.b, c.alpha);
  pls.col0(15);
}

/// Lengths of the layout are in PLplot character heights (plschr; the unit of plmtex's
/// displacements). The cairo drivers hand that height to Pango as a font size in points, and
/// Pango renders at 96 dpi on the drivers' 72-dpi surfaces: the font's em is 4/3 character
/// heights.
constexpr double kEmPerChar = 96.0 / 72.0;
/// Text width per character [character heights] of the cairo drivers' sans font (DejaVu Sans):
/// digits are 0.636 em, so 0.85; lower-case text averages less (0.55 em), 0.8 errs towards
/// room.
constexpr double kDigitAspect = 0.85, kTextAspect = 0.8;
/// The legend (drawn by us, not by pllegend, whose spacing depends on the subpage's aspect)
/// [character heights]: gap below it to the data box, padding inside its frame, row pitch, the
/// line sample, the gap from sample to text and between columns.
constexpr double kLegendGap = 0.7, kLegendPad = 0.45, kLegendPitch = 1.6, kLegendSample = 2.4,
                 kLegendTextGap = 0.6, kLegendColumnGap = 1.4;

/// Characters of a UTF-8 string as drawn (code points: "²" is one; combining marks such as the
/// dot of "l̇" and PLplot's sub-/superscript escapes #d and #u take no width).
std::size_t text_chars(const std::string& s) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c == '#' && i + 1 < s.size() && (s[i + 1] == 'd' || s[i + 1] == 'u')) {
      ++i;
      continue;
    }
    // U+0300..U+036F (combining diacritical marks): UTF-8 0xCC 0x80 .. 0xCD 0xAF.
    if ((c == 0xCC ||
         (c == 0xCD && i + 1 < s.size() && static_cast<unsigned char>(s[i + 1]) <= 0xAF)))
      continue;
    n += (c & 0xC0) != 0x80;
  }
  return n;
}

// Where PLplot puts the labels around the data box [character heights from its edge to the
// text's reference point]: x tick labels 1.5 below (plbox), the x-axis label kXLabelDisp below
// (our plmtex), y tick labels (option "v", horizontal) right-aligned 0.5 left of it, the title
// kTitleDisp above the box (or above the legend). The cairo drivers put the baseline half a
// character height below the reference point (rotated text: towards the box on the left
// side), so text reaches kBaselineSide (descenders: 0.5 + 0.24 em) from its reference on the
// baseline side and kAscentSide (ascenders: 0.76 em − 0.5) on the other; digits and capitals
// 0.47 on that side.
constexpr double kXLabelDisp = 2.9, kTitleDisp = 1.2, kBaselineSide = 0.85, kAscentSide = 0.55;

std::size_t max_label_chars(double lo, double hi, double step) {
  std::size_t n = 1;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", std::abs(v) < 1e-12 * step ? 0.0 : v);
    n = std::max(n, std::strlen(buf));
  }
  return n;
}

}  // namespace

double nice_tick_step(double range, int max_labels) {
  AWEFARM_DEMAND(range > 0);
  max_labels = std::max(max_labels, 2);
  const double raw = range / (max_labels - 1);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw * (1 - 1e-12)) return m * p;
  return 10 * p;
}

PanelLayout compute_layout(const Panel& p, const LayoutMetrics& m) {
  PanelLayout L;
  // PLplot's standard viewport (plvsta) in subpage-normalised coordinates, less a band at the
  // top for the legend: the legend sits above the data box, never on it or on the tick labels.
  double x0 = m.vsta[0], x1 = m.vsta[1], y0 = m.vsta[2], y1 = m.vsta[3];
  const double ch = m.char_mm;
  int n = 0;
  std::size_t chars = 0;
  for (const auto& q : p.prims())
    if (!q.legend.empty()) {
      ++n;
      chars = std::max(chars, text_chars(q.legend));
    }
  L.legend_entries = n;
  double legend_w = 0, legend_h = 0;  // [mm]
  if (n > 0) {
    // As many columns as fit the data box (at least one), row-major, in a band above the box.
    const double w_mm = (x1 - x0) * m.width_mm;
    const double entry_mm =
        (kLegendSample + kLegendTextGap + kTextAspect * static_cast<double>(chars)) * ch;
    auto width_of = [&](int cols) {
      return cols * entry_mm + ((cols - 1) * kLegendColumnGap + 2 * kLegendPad) * ch;
    };
    int cols = n;
    while (cols > 1 && width_of(cols) > w_mm) --cols;
    L.legend_columns = cols;
    L.legend_rows = (n + cols - 1) / cols;
    legend_w = width_of(cols);
    legend_h = (L.legend_rows * kLegendPitch + 2 * kLegendPad) * ch;
    L.legend_estimate_mm = legend_w;
    L.legend_band_mm = legend_h + kLegendGap * ch;
    y1 -= L.legend_band_mm / m.height_mm;
  }
  double xmin = p.xmin_, xmax = p.xmax_, ymin = p.ymin_, ymax = p.ymax_;
  if (p.equal_aspect_ && p.fill_box_) {
    // Equal data units on both axes: the limits widened about their centre to the box.
    const double w = (x1 - x0) * m.width_mm, h = (y1 - y0) * m.height_mm;
    if (w > 0 && h > 0) {
      const double dx = xmax - xmin, dy = ymax - ymin;
      if (dy / dx < h / w) {
        const double c = 0.5 * (ymin + ymax), half = 0.5 * dx * h / w;
        ymin = c - half;
        ymax = c + half;
      } else {
        const double c = 0.5 * (xmin + xmax), half = 0.5 * dy * w / h;
        xmin = c - half;
        xmax = c + half;
      }
    }
  } else if (p.equal_aspect_) {
    // Equal data units on both axes: the largest such box inside, centred.
    const double want = (p.ymax_ - p.ymin_) / (p.xmax_ - p.xmin_);  // height/width [mm/mm]
    const double w = (x1 - x0) * m.width_mm, h = (y1 - y0) * m.height_mm;
    if (h / w > want) {
      const double hh = w * want / m.height_mm, c = y0;  // keep the box at the bottom: the
      y1 = c + hh;                                       // band above stays next to it
    } else {
      const double ww = h / want / m.width_mm, c = 0.5 * (x0 + x1);
      x0 = c - 0.5 * ww;
      x1 = c + 0.5 * ww;
    }
  }
  L.data = {x0, x1, y0, y1};
  L.limits = {xmin, xmax, ymin, ymax};
  if (n > 0) {
    // Centred above the box, or moved sideways (over the margins) as far as it takes to stay on
    // the panel's share of the figure; wider than that: centred on it.
    const double hw = 0.5 * legend_w / m.width_mm, c = 0.5 * (x0 + x1);
    double shift = 0;
    if (2 * hw >= 1)
      shift = 0.5 - c;
    else if (c - hw < 0)
      shift = hw - c;
    else if (c + hw > 1)
      shift = 1 - (c + hw);
    const double b = y1 + kLegendGap * ch / m.height_mm;
    L.legend = {c + shift - hw, c + shift + hw, b, b + legend_h / m.height_mm};
  }

  // Tick steps with room for every label: x labels side by side, y labels one above the other.
  const double w_mm = (x1 - x0) * m.width_mm, h_mm = (y1 - y0) * m.height_mm;
  double xstep = nice_tick_step(xmax - xmin, 12);
  for (int k = 0; k < 30; ++k) {
    const double label_mm =
        (kDigitAspect * static_cast<double>(max_label_chars(xmin, xmax, xstep)) + 1.0) * ch;
    const double labels = std::floor((xmax - xmin) / xstep) + 1;
    if (labels * label_mm <= w_mm) break;
    xstep = nice_tick_step(xmax - xmin, std::max(2, static_cast<int>(labels) - 1));
  }
  L.x_tick = xstep;
  // At least 3 labels' worth of steps, so that at least two fall inside the range.
  L.y_tick = nice_tick_step(ymax - ymin, std::clamp(static_cast<int>(h_mm / (1.8 * ch)), 3, 10));
  return L;
}

PanelLayout fit_layout(const Panel& p, double width_mm, double height_mm, double char_mm,
                       const std::array<double, 4>* margins_mm) {
  AWEFARM_DEMAND(width_mm > 0 && height_mm > 0 && char_mm > 0);
  LayoutMetrics m;
  m.width_mm = width_mm;
  m.height_mm = height_mm;
  m.char_mm = char_mm;
  // Margins [character heights] from the panel's own labels; the y tick labels' width depends on
  // the y step, which depends on the box height: iterate until the width settles.
  const bool xl = !p.xlabel_.empty(), yl = !p.ylabel_.empty(), tl = !p.title_.empty();
  const double bottom = xl                            ? kXLabelDisp + kBaselineSide + 0.2
                        : p.x_tick_labels_ && p.axes_ ? 2.3
                                                      : 0.6;
  const double top = tl ? kTitleDisp + kAscentSide + 0.4 : 0.8;
  std::size_t ny = 4, nx = max_label_chars(p.xmin_, p.xmax_, nice_tick_step(p.xmax_ - p.xmin_, 12));
  PanelLayout L;
  for (int pass = 0; pass < 4; ++pass) {
    const double ticks = p.axes_ ? 0.5 + kDigitAspect * static_cast<double>(ny) : 0.2;
    const double ydisp = ticks + 0.3 + kBaselineSide;  // the rotated y label, 0.3 from them
    const double left = yl ? ydisp + kAscentSide + 0.3 : ticks + 0.3;
    const double right =
        p.axes_ ? std::max(1.0, 0.5 * kDigitAspect * static_cast<double>(nx) + 0.3) : 0.5;
    // The data box keeps at least a fifth of the subpage either way.
    const double x0 = std::min(left * char_mm / width_mm, 0.6);
    const double x1 = std::max(1 - right * char_mm / width_mm, x0 + 0.2);
    const double y0 = std::min(bottom * char_mm / height_mm, 0.6);
    const double y1 = std::max(1 - top * char_mm / height_mm, y0 + 0.2);
    m.vsta = {x0, x1, y0, y1};
    L = compute_layout(p, m);
    L.y_label_disp = ydisp;
    L.frame_height_mm = (y0 + 1 - y1) * height_mm + L.legend_band_mm;
    L.margins_mm = {x0 * width_mm, (1 - x1) * width_mm, y0 * height_mm,
                    (1 - y1) * height_mm + L.legend_band_mm};
    const std::size_t ny2 = max_label_chars(L.limits[2], L.limits[3], L.y_tick);
    nx = max_label_chars(L.limits[0], L.limits[1], L.x_tick);
    if (ny2 == ny) break;
    ny = ny2;
  }
  if (margins_mm) {
    // The given margins (the largest of a row or column): the box as they leave it, the y label
    // at the left margin's edge (aligned with the other panels' of the column).
    const auto& g = *margins_mm;
    const double x0 = std::min(g[0] / width_mm, 0.6), x1 = std::max(1 - g[1] / width_mm, x0 + 0.2);
    const double y0 = std::min(g[2] / height_mm, 0.6);
    const double y1 = std::max(1 - (g[3] - L.legend_band_mm) / height_mm, y0 + 0.2);
    m.vsta = {x0, x1, y0, y1};
    L = compute_layout(p, m);
    L.y_label_disp = yl ? g[0] / char_mm - kAscentSide - 0.3 : 0;
    L.frame_height_mm = (y0 + 1 - y1) * height_mm + L.legend_band_mm;
    L.margins_mm = g;
  }
  if (tl) {
    const double c = 0.5 * (L.data[0] + L.data[1]);
    const double half =
        0.5 * kTextAspect * static_cast<double>(text_chars(p.title_)) * char_mm / width_mm;
    L.title_span = {c - half, c + half};
  }
  return L;
}

namespace {

/// Draws panel `p` in `rect` (normalised page coordinates {x0, x1, y0, y1}; the page is PLplot's
/// one subpage) of `width_mm` × `height_mm`, with characters `char_mm` high; `line_scale`
/// converts Panel line widths to device units.
/// Draws the primitives of `p` into the current viewport and window; returns the ones with a
/// legend entry (second: 1 for markers).
std::vector<std::pair<const Panel::Prim*, int>> draw_prims(plstream& pls, const Panel& p,
                                                           const std::array<double, 4>& lim,
                                                           double line_scale) {
  std::vector<std::pair<const Panel::Prim*, int>> legend;
  for (const auto& q : p.prims()) {
    use_color(pls, q.color);
    pls.width(q.width * line_scale);
    pls.lsty(q.style == LineStyle::kSolid ? 1 : q.style == LineStyle::kDashed ? 3 : 2);
    const int n = static_cast<int>(q.x.size());
    switch (q.kind) {
      case Panel::Prim::kLine:
        pls.line(n, q.x.data(), q.y.data());
        break;
      case Panel::Prim::kPolygon:
        pls.fill(n, q.x.data(), q.y.data());
        break;
      case Panel::Prim::kEllipse:
        pls.arc(q.x[0], q.y[0], q.a, q.b, 0, 360, q.rotation, q.filled);
        break;
      case Panel::Prim::kMarkers:
        pls.poin(n, q.x.data(), q.y.data(), 17);
        break;
      case Panel::Prim::kArrow: {
        pls.line(2, q.x.data(), q.y.data());
        // Arrow head: two short strokes at ±25° from the shaft, 4 % of the panel width long.
        const double dx = q.x[1] - q.x[0], dy = q.y[1] - q.y[0];
        const double ang = std::atan2(dy, dx), len = 0.04 * (lim[1] - lim[0]);
        for (double s : {-1.0, 1.0}) {
          const double a = ang + std::numbers::pi + s * 25 * std::numbers::pi / 180;
          double hx[2] = {q.x[1], q.x[1] + len * std::cos(a)};
          double hy[2] = {q.y[1], q.y[1] + len * std::sin(a)};
          pls.line(2, hx, hy);
        }
        break;
      }
      case Panel::Prim::kText:
        pls.ptex(q.x[0], q.y[0], 1, 0, q.just, q.text.c_str());
        break;
    }
    pls.lsty(1);
    if (!q.legend.empty()) legend.emplace_back(&q, q.kind == Panel::Prim::kMarkers ? 1 : 0);
  }
  return legend;
}

PanelLayout draw_panel(plstream& pls, const Panel& p, const std::array<double, 4>& rect,
                       double width_mm, double height_mm, double char_mm, double line_scale,
                       const std::array<double, 4>* margins_mm) {
  LayoutMetrics m;
  m.width_mm = width_mm;
  m.height_mm = height_mm;
  m.char_mm = char_mm;
  PanelLayout lay = fit_layout(p, m.width_mm, m.height_mm, m.char_mm, margins_mm);
  const double rw = rect[1] - rect[0], rh = rect[3] - rect[2];
  lay.data_page = {rect[0] + lay.data[0] * rw, rect[0] + lay.data[1] * rw,
                   rect[2] + lay.data[2] * rh, rect[2] + lay.data[3] * rh};
  const auto& lim = lay.limits;
  pls.vpor(lay.data_page[0], lay.data_page[1], lay.data_page[2], lay.data_page[3]);
  pls.wind(lim[0], lim[1], lim[2], lim[3]);
  const auto legend = draw_prims(pls, p, lim, line_scale);
  use_color(pls, colors::kBlack);
  pls.width(line_scale);
  if (p.axes_) pls.box(p.x_tick_labels_ ? "bcnst" : "bcst", lay.x_tick, 0, "bcnstv", lay.y_tick, 0);
  if (!p.xlabel_.empty()) pls.mtex("b", kXLabelDisp, 0.5, 0.5, p.xlabel_.c_str());
  if (!p.ylabel_.empty()) pls.mtex("l", lay.y_label_disp, 0.5, 0.5, p.ylabel_.c_str());
  // The title above the box, or above the legend.
  const double title_disp =
      kTitleDisp +
      (lay.legend_entries > 0 ? (lay.legend[3] - lay.data[3]) * m.height_mm : 0) / m.char_mm;
  if (!p.title_.empty()) pls.mtex("t", title_disp, 0.5, 0.5, p.title_.c_str());
  if (!legend.empty()) {
    // The legend in its own viewport, world units mm from its lower left corner.
    const auto& g = lay.legend;
    const double gw = (g[1] - g[0]) * m.width_mm, gh = (g[3] - g[2]) * m.height_mm;
    const double ch = m.char_mm;
    pls.vpor(rect[0] + g[0] * rw, rect[0] + g[1] * rw, rect[2] + g[2] * rh, rect[2] + g[3] * rh);
    pls.wind(0, gw, 0, gh);
    PLFLT fx[4] = {0, gw, gw, 0}, fy[4] = {0, 0, gh, gh};
    use_color(pls, Color{255, 255, 255});
    pls.fill(4, fx, fy);
    use_color(pls, colors::kBlack);
    pls.width(line_scale);
    pls.box("bc", 0, 0, "bc", 0, 0);  // the frame
    const double entry_w =
        (gw - (2 * kLegendPad + (lay.legend_columns - 1) * kLegendColumnGap) * ch) /
        lay.legend_columns;
    for (std::size_t i = 0; i < legend.size(); ++i) {
      const auto* q = legend[i].first;
      const int row = static_cast<int>(i) / lay.legend_columns,
                col = static_cast<int>(i) % lay.legend_columns;
      const double x = (kLegendPad + col * kLegendColumnGap) * ch + col * entry_w;
      const double y = gh - (kLegendPad + (row + 0.5) * kLegendPitch) * ch;
      use_color(pls, q->color);
      if (legend[i].second) {
        PLFLT px = x + 0.5 * kLegendSample * ch, py = y;
        pls.poin(1, &px, &py, 17);
      } else {
        pls.width(q->width * line_scale);
        pls.lsty(q->style == LineStyle::kSolid ? 1 : q->style == LineStyle::kDashed ? 3 : 2);
        PLFLT lx[2] = {x, x + kLegendSample * ch}, ly[2] = {y, y};
        pls.line(2, lx, ly);
        pls.lsty(1);
      }
      use_color(pls, colors::kBlack);
      pls.ptex(x + (kLegendSample + kLegendTextGap) * ch, y, 1, 0, 0.0, q->legend.c_str());
    }
  }
  // Insets over the data box: white ground, the inset's primitives, a frame.
  for (const auto& [box, in] : p.insets()) {
    const auto& d = lay.data_page;
    const double bw = d[1] - d[0], bh = d[3] - d[2];
    double ix0 = d[0] + box[0] * bw, ix1 = d[0] + box[1] * bw, iy0 = d[2] + box[2] * bh,
           iy1 = d[2] + box[3] * bh;
    const std::array<double, 4> il{in.xmin_, in.xmax_, in.ymin_, in.ymax_};
    if (in.equal_aspect_) {
      // Shrink towards the corner of the data box the inset's box is nearest to.
      const double w = (ix1 - ix0) * width_mm / rw, h = (iy1 - iy0) * height_mm / rh;
      const double want = (il[3] - il[2]) / (il[1] - il[0]);
      const bool right = box[0] + box[1] > 1, top = box[2] + box[3] > 1;
      if (h / w > want) {
        const double hh = w * want * rh / height_mm;
        if (top)
          iy0 = iy1 - hh;
        else
          iy1 = iy0 + hh;
      } else {
        const double ww = h / want * rw / width_mm;
        if (right)
          ix0 = ix1 - ww;
        else
          ix1 = ix0 + ww;
      }
    }
    pls.vpor(ix0, ix1, iy0, iy1);
    pls.wind(0, 1, 0, 1);
    PLFLT fx[4] = {0, 1, 1, 0}, fy[4] = {0, 0, 1, 1};
    use_color(pls, Color{255, 255, 255});
    pls.fill(4, fx, fy);
    pls.wind(il[0], il[1], il[2], il[3]);
    draw_prims(pls, in, il, line_scale);
    use_color(pls, colors::kBlack);
    pls.width(line_scale);
    pls.box("bc", 0, 0, "bc", 0, 0);
  }
  return lay;
}

}  // namespace

namespace {
/// True if the file ends the way a complete file of its format ends (PLplot's cairo drivers
/// do not report write errors, so a disk that fills up leaves a truncated file behind).
bool complete_image(const std::filesystem::path& path, ImageFormat f) {
  std::FILE* fp = std::fopen(path.c_str(), "rb");
  if (!fp) return false;
  std::string tail(64, '\0');
  std::fseek(fp, 0, SEEK_END);
  const long size = std::ftell(fp);
  const long n = std::min<long>(size, static_cast<long>(tail.size()));
  std::fseek(fp, size - n, SEEK_SET);
  tail.resize(std::fread(tail.data(), 1, static_cast<std::size_t>(n), fp));
  std::string head(8, '\0');
  std::fseek(fp, 0, SEEK_SET);
  head.resize(std::fread(head.data(), 1, head.size(), fp));
  const bool read_ok = !std::ferror(fp);
  std::fclose(fp);
  if (!read_ok) return false;
  switch (f) {
    case ImageFormat::kPng:  // signature, and the IEND chunk (+ CRC) as the last 12 bytes
      return head.starts_with("\x89PNG") && tail.size() >= 12 &&
             tail.compare(tail.size() - 8, 4, "IEND") == 0;
    case ImageFormat::kPdf:
      return head.starts_with("%PDF") && tail.find("%%EOF") != std::string::npos;
    case ImageFormat::kSvg:
      return tail.find("</svg>") != std::string::npos;
  }
  return false;
}
}  // namespace

double Figure::height_in() const {
  // In PLplot millimetres of the nominal size (the layout scales with the page).
  const double ch = kFontPt / kEmPerChar * 25.4 / 72;
  double need = 0;
  for (int r = 0; r < rows_; ++r) {
    double row = 0;
    for (int c = 0; c < cols_; ++c) {
      const Panel& p = panels_[r * cols_ + c];
      const double col_w = width_in_ * 25.4 * (col_x_[c + 1] - col_x_[c]);
      if (!p.equal_aspect_ || p.fill_box_) return height_in_;
      const auto L = fit_layout(p, col_w, 1000, ch);  // a tall subpage: the width limits
      row = std::max(row, L.frame_height_mm + (L.data[3] - L.data[2]) * 1000);
    }
    need += row;
  }
  return std::min(height_in_, need / 25.4 + 0.05);
}

std::array<int, 2> Figure::page_size(ImageFormat f) const {
  const double k = 72.0 * units_per_pt(f);
  return {static_cast<int>(std::lround(width_in_ * k)),
          static_cast<int>(std::lround(height_in() * k))};
}

std::vector<std::filesystem::path> Figure::save(const std::filesystem::path& stem,
                                                const std::vector<ImageFormat>& formats) const {
  std::lock_guard lock(plplot_mutex);
  std::vector<std::filesystem::path> written;
  for (auto f : formats) {
    auto path = stem;
    path += "." + extension(f);
    // PLplot renders to a temporary name; only a complete file is renamed into place
    // (io/atomic_file.hpp), else WriteError.
    io::produce_file_atomic(
        path,
        [&](const std::filesystem::path& tmp) {
          render(tmp, f);
          if (f == ImageFormat::kSvg) {
            const auto [w, h] = page_size(ImageFormat::kPdf);  // the nominal size in points
            set_svg_size(tmp, w, h);
          }
        },
        [f](const std::filesystem::path& tmp) { return complete_image(tmp, f); });
    written.push_back(path);
  }
  return written;
}

void Figure::render(const std::filesystem::path& tmp, ImageFormat f) const {
  {
    plstream pls;
    pls.sdev(device(f));
    pls.sfnam(tmp.string().c_str());
    const auto [w, h] = page_size(f);
    pls.spage(0, 0, w, h, 0, 0);
    pls.scolbg(255, 255, 255);
    pls.ssub(1, 1);  // one subpage: the panels are placed by us (rows of unequal height)
    pls.init();
    // After plinit (which sets its own defaults from the page size): text, ticks and
    // markers of the nominal size, in PLplot millimetres.
    const double k = units_per_pt(f);
    const double ch = kFontPt / kEmPerChar * k / kUnitsPerMm;  // a kFontPt em
    pls.schr(ch, 1.0);
    pls.smaj(kMajorTickPt * k / kUnitsPerMm, 1.0);
    pls.smin(kMinorTickPt * k / kUnitsPerMm, 1.0);
    pls.ssym(kMarkerPt * k / kUnitsPerMm, 1.0);
    // Tick labels as plain numbers up to 6 digits ("-1000", not "-1 … 1 (x10³)"): the layout
    // sizes the margins for the %g text of every label.
    pls.sxax(6, 0);
    pls.syax(6, 0);
    pls.adv(0);
    PLFLT mx0, mx1, my0, my1;
    pls.gspa(mx0, mx1, my0, my1);
    const double page_w = mx1 - mx0, page_h = my1 - my0;
    auto col_w = [&](int c) { return page_w * (col_x_[c + 1] - col_x_[c]); };
    // Row heights: every row's data boxes equally high, each row adding its own margins
    // (a row with x tick labels and an axis label is taller than one without).
    std::vector<double> frame(rows_, 0.0), row_h(rows_, page_h / rows_);
    for (int r = 0; r < rows_; ++r)
      for (int c = 0; c < cols_; ++c)
        frame[r] = std::max(frame[r],
                            fit_layout(panels_[r * cols_ + c], col_w(c), 1000, ch).frame_height_mm);
    double frames = 0;
    for (double v : frame) frames += v;
    const double box = (page_h - frames) / rows_;
    if (box > 0.25 * page_h / rows_)
      for (int r = 0; r < rows_; ++r) row_h[r] = box + frame[r];
    // Shared margins: the panels of a column get the largest left and right margin of the
    // column (stacked panels share one x axis, aligned to the pixel), those of a row the
    // largest bottom and top (equally high boxes), each panel's own laid out at its size.
    std::vector<std::array<double, 4>> margins(panels_.size());
    std::vector<double> left(cols_, 0.0), right(cols_, 0.0), bottom(rows_, 0.0), up(rows_, 0.0);
    for (int r = 0; r < rows_; ++r)
      for (int c = 0; c < cols_; ++c) {
        const auto g = fit_layout(panels_[r * cols_ + c], col_w(c), row_h[r], ch).margins_mm;
        left[c] = std::max(left[c], g[0]);
        right[c] = std::max(right[c], g[1]);
        bottom[r] = std::max(bottom[r], g[2]);
        up[r] = std::max(up[r], g[3]);
      }
    for (int r = 0; r < rows_; ++r)
      for (int c = 0; c < cols_; ++c)
        margins[r * cols_ + c] = {left[c], right[c], bottom[r], up[r]};
    layouts_.clear();
    double top = 1.0;  // [normalised page]
    for (int r = 0; r < rows_; ++r) {
      const double h = row_h[r] / page_h;
      for (int c = 0; c < cols_; ++c)
        layouts_.push_back(draw_panel(pls, panels_[r * cols_ + c],
                                      {col_x_[c], col_x_[c + 1], top - h, top}, col_w(c), row_h[r],
                                      ch, kLinePt * k, &margins[r * cols_ + c]));
      top -= h;
    }
    PLFLT def, ht, xp, yp;
    PLINT xleng, yleng, xoff, yoff;
    pls.gchr(def, ht);
    pls.gpage(xp, yp, xleng, yleng, xoff, yoff);
    rendered_em_ = ht * kEmPerChar * kUnitsPerMm;
    rendered_width_ = xleng;
  }  // the stream's destructor (plend) finishes and closes the file
}

}  // namespace awefarm::plot

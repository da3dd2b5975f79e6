#include "awefarm/io/figure.hpp"

#include <plplot/plstream.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <numbers>

#include "awefarm/core/error.hpp"
#include "awefarm/io/atomic_file.hpp"

namespace awefarm::io {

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

Figure::Figure(int width, int height, int rows, int cols)
    : width_(width), height_(height), rows_(rows), cols_(cols), panels_(rows * cols) {
  AWEFARM_DEMAND(width > 0 && height > 0 && rows > 0 && cols > 0);
}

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

/// Text width per character as a fraction of the character height (PLplot's cairo sans font,
/// digits and lower case; a generous average so that estimates err towards more room).
constexpr double kCharAspect = 0.62;
constexpr double kLegendTextScale = 1.0, kLegendSpacing = 1.7, kLegendPlotWidth = 0.05;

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
      chars = std::max(chars, q.legend.size());
    }
  L.legend_entries = n;
  if (n > 0) {
    const double w_mm = (x1 - x0) * m.width_mm;
    const double entry_mm =
        kLegendPlotWidth * w_mm +
        (1.5 + kCharAspect * kLegendTextScale * static_cast<double>(chars)) * ch;
    L.legend_columns = std::clamp(static_cast<int>(w_mm / entry_mm), 1, n);
    L.legend_rows = (n + L.legend_columns - 1) / L.legend_columns;
    const double band_mm = (L.legend_rows * kLegendSpacing * kLegendTextScale + 1.0) * ch;
    y1 -= band_mm / m.height_mm;
  }
  if (p.equal_aspect_) {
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
  // Tick steps with room for every label: x labels side by side, y labels one above the other.
  const double w_mm = (x1 - x0) * m.width_mm, h_mm = (y1 - y0) * m.height_mm;
  double xstep = nice_tick_step(p.xmax_ - p.xmin_, 12);
  for (int k = 0; k < 30; ++k) {
    const double label_mm =
        (kCharAspect * static_cast<double>(max_label_chars(p.xmin_, p.xmax_, xstep)) + 1.0) * ch;
    const double labels = std::floor((p.xmax_ - p.xmin_) / xstep) + 1;
    if (labels * label_mm <= w_mm) break;
    xstep = nice_tick_step(p.xmax_ - p.xmin_, std::max(2, static_cast<int>(labels) - 1));
  }
  L.x_tick = xstep;
  L.y_tick =
      nice_tick_step(p.ymax_ - p.ymin_, std::clamp(static_cast<int>(h_mm / (2.2 * ch)), 2, 10));
  return L;
}

namespace {

PanelLayout draw_panel(plstream& pls, const Panel& p, int index, int rows, int cols) {
  pls.adv(0);
  pls.vsta();
  // Metrics of this subpage: PLplot's standard viewport, the subpage size and the character
  // height in mm.
  LayoutMetrics m;
  {
    PLFLT a, b, c, d;
    pls.gvpd(a, b, c, d);  // normalised device (page) coordinates
    const int r = index / cols, col = index % cols;
    const double sx = 1.0 / cols, sy = 1.0 / rows, ox = col * sx, oy = 1.0 - (r + 1) * sy;
    m.vsta = {(a - ox) / sx, (b - ox) / sx, (c - oy) / sy, (d - oy) / sy};
    PLFLT mx0, mx1, my0, my1;
    pls.gspa(mx0, mx1, my0, my1);
    m.width_mm = mx1 - mx0;
    m.height_mm = my1 - my0;
    PLFLT def, ht;
    pls.gchr(def, ht);
    m.char_mm = ht;
  }
  PanelLayout lay = compute_layout(p, m);
  pls.vpor(lay.data[0], lay.data[1], lay.data[2], lay.data[3]);
  pls.wind(p.xmin_, p.xmax_, p.ymin_, p.ymax_);
  std::vector<std::pair<const Panel::Prim*, int>> legend;
  for (const auto& q : p.prims()) {
    use_color(pls, q.color);
    pls.width(q.width);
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
        const double ang = std::atan2(dy, dx), len = 0.04 * (p.xmax_ - p.xmin_);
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
  use_color(pls, colors::kBlack);
  pls.width(1);
  pls.box("bcnst", lay.x_tick, 0, "bcnstv", lay.y_tick, 0);
  pls.lab(p.xlabel_.c_str(), p.ylabel_.c_str(), "");
  double title_disp = 1.6;  // [character heights above the data box]
  if (!legend.empty()) {
    const int n = static_cast<int>(legend.size());
    pls.scol0a(14, 0, 0, 0, 1.0);  // slot 14: black text and bounding box
    std::vector<PLINT> opts(n), text_colors(n, 14), line_colors(n, 15), line_styles(n, 1),
        marker_colors(n, 15), box_colors(n), box_patterns(n);
    std::vector<PLFLT> line_widths(n), marker_scales(n, 1.0), box_scales(n), box_line_widths(n);
    std::vector<const char*> texts(n), symbols(n, "#(135)");
    std::vector<PLINT> nsymbols(n, 1);
    // PLplot legends take colour-map indices: use slots 1..n for the entries.
    for (int i = 0; i < n; ++i) {
      const auto* q = legend[i].first;
      pls.scol0a(i + 1, q->color.r, q->color.g, q->color.b, q->color.alpha);
      line_colors[i] = marker_colors[i] = i + 1;
      opts[i] = legend[i].second ? PL_LEGEND_SYMBOL : PL_LEGEND_LINE;
      line_widths[i] = q->width;
      line_styles[i] = q->style == LineStyle::kSolid ? 1 : q->style == LineStyle::kDashed ? 3 : 2;
      texts[i] = q->legend.c_str();
    }
    // Above the data box, outside it (centred), in the rows and columns the layout reserved.
    const double y_off = 0.25 * m.char_mm / ((lay.data[3] - lay.data[2]) * m.height_mm);
    PLFLT lw = 0, lh = 0;
    pls.legend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX | PL_LEGEND_ROW_MAJOR,
               PL_POSITION_TOP | PL_POSITION_OUTSIDE, 0.0, y_off, kLegendPlotWidth, 0, 14, 1,
               lay.legend_rows, lay.legend_columns, n, opts.data(), 1.0, kLegendTextScale,
               kLegendSpacing, 0.0, text_colors.data(), texts.data(), box_colors.data(),
               box_patterns.data(), box_scales.data(), box_line_widths.data(), line_colors.data(),
               line_styles.data(), line_widths.data(), marker_colors.data(), marker_scales.data(),
               nsymbols.data(), symbols.data());
    // The legend's box as PLplot drew it (its size in normalised viewport units), in
    // subpage-normalised coordinates like the data box.
    const double vw = lay.data[1] - lay.data[0], vh = lay.data[3] - lay.data[2];
    lay.legend = {lay.data[0] + (0.5 - 0.5 * lw) * vw, lay.data[0] + (0.5 + 0.5 * lw) * vw,
                  lay.data[3] + y_off * vh, lay.data[3] + (y_off + lh) * vh};
    title_disp += (y_off + lh) * vh * m.height_mm / m.char_mm;
  }
  if (!p.title_.empty()) pls.mtex("t", title_disp, 0.5, 0.5, p.title_.c_str());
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

std::vector<std::filesystem::path> Figure::save(const std::filesystem::path& stem,
                                                const std::vector<ImageFormat>& formats) const {
  std::lock_guard lock(plplot_mutex);
  std::vector<std::filesystem::path> written;
  for (auto f : formats) {
    auto path = stem;
    path += "." + extension(f);
    // PLplot renders to a temporary name; only a complete file is renamed into place
    // (io/atomic_file.hpp), else WriteError.
    produce_file_atomic(
        path,
        [&](const std::filesystem::path& tmp) {
          plstream pls;
          pls.sdev(device(f));
          pls.sfnam(tmp.string().c_str());
          pls.spage(0, 0, width_, height_, 0, 0);
          pls.scolbg(255, 255, 255);
          pls.ssub(cols_, rows_);
          pls.schr(0, kCharScale);
          pls.init();
          layouts_.clear();
          for (std::size_t i = 0; i < panels_.size(); ++i)
            layouts_.push_back(draw_panel(pls, panels_[i], static_cast<int>(i), rows_, cols_));
        },  // the stream's destructor (plend) finishes and closes the file
        [f](const std::filesystem::path& tmp) { return complete_image(tmp, f); });
    written.push_back(path);
  }
  return written;
}

}  // namespace awefarm::io

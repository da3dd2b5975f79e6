#include "awefarm/io/figure.hpp"

#include <plplot/plstream.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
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
  xmin_ = xmin; xmax_ = xmax; ymin_ = ymin; ymax_ = ymax;
  equal_aspect_ = equal_aspect;
}
void Panel::set_labels(std::string x, std::string y, std::string title) {
  xlabel_ = std::move(x); ylabel_ = std::move(y); title_ = std::move(title);
}
void Panel::line(std::vector<double> x, std::vector<double> y, Color c, double width,
                 LineStyle style, std::string legend) {
  AWEFARM_DEMAND(x.size() == y.size());
  Prim p = make_prim(Prim::kLine, std::move(x), std::move(y), c);
  p.width = width; p.style = style; p.legend = std::move(legend);
  prims_.push_back(std::move(p));
}
void Panel::polygon(std::vector<double> x, std::vector<double> y, Color fill) {
  AWEFARM_DEMAND(x.size() == y.size());
  prims_.push_back(make_prim(Prim::kPolygon, std::move(x), std::move(y), fill));
}
void Panel::ellipse(double x, double y, double a, double b, double rotation_deg, Color c,
                    bool filled, double width) {
  Prim p = make_prim(Prim::kEllipse, {x}, {y}, c);
  p.a = a; p.b = b; p.rotation = rotation_deg; p.filled = filled; p.width = width;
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
  p.text = std::move(s); p.just = just;
  prims_.push_back(std::move(p));
}

std::string extension(ImageFormat f) {
  switch (f) {
    case ImageFormat::kSvg: return "svg";
    case ImageFormat::kPng: return "png";
    case ImageFormat::kPdf: return "pdf";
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
    case ImageFormat::kSvg: return "svgcairo";
    case ImageFormat::kPng: return "pngcairo";
    case ImageFormat::kPdf: return "pdfcairo";
  }
  return "";
}

// Colour-map-0 slot used for every primitive: set the slot, then select it.
void use_color(plstream& pls, Color c) {
  pls.scol0a(15, c.r, c.g, c.b, c.alpha);
  pls.col0(15);
}

void draw_panel(plstream& pls, const Panel& p) {
  pls.adv(0);
  pls.vsta();
  if (p.equal_aspect_) {
    pls.wind(p.xmin_, p.xmax_, p.ymin_, p.ymax_);
    pls.vasp((p.ymax_ - p.ymin_) / (p.xmax_ - p.xmin_));
  }
  pls.wind(p.xmin_, p.xmax_, p.ymin_, p.ymax_);
  std::vector<std::pair<const Panel::Prim*, int>> legend;
  for (const auto& q : p.prims()) {
    use_color(pls, q.color);
    pls.width(q.width);
    pls.lsty(q.style == LineStyle::kSolid ? 1 : q.style == LineStyle::kDashed ? 3 : 2);
    const int n = static_cast<int>(q.x.size());
    switch (q.kind) {
      case Panel::Prim::kLine: pls.line(n, q.x.data(), q.y.data()); break;
      case Panel::Prim::kPolygon: pls.fill(n, q.x.data(), q.y.data()); break;
      case Panel::Prim::kEllipse:
        pls.arc(q.x[0], q.y[0], q.a, q.b, 0, 360, q.rotation, q.filled);
        break;
      case Panel::Prim::kMarkers: pls.poin(n, q.x.data(), q.y.data(), 17); break;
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
      case Panel::Prim::kText: pls.ptex(q.x[0], q.y[0], 1, 0, q.just, q.text.c_str()); break;
    }
    pls.lsty(1);
    if (!q.legend.empty()) legend.emplace_back(&q, q.kind == Panel::Prim::kMarkers ? 1 : 0);
  }
  use_color(pls, colors::kBlack);
  pls.width(1);
  pls.box("bcnst", 0, 0, "bcnstv", 0, 0);
  pls.lab(p.xlabel_.c_str(), p.ylabel_.c_str(), p.title_.c_str());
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
    PLFLT lw, lh;
    pls.legend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
               PL_POSITION_TOP | PL_POSITION_RIGHT | PL_POSITION_INSIDE, 0.02, 0.02, 0.08, 0, 14,
               1, 0, 0, n, opts.data(), 1.0, 0.7, 1.8, 0.0, text_colors.data(), texts.data(),
               box_colors.data(), box_patterns.data(), box_scales.data(), box_line_widths.data(),
               line_colors.data(), line_styles.data(), line_widths.data(), marker_colors.data(),
               marker_scales.data(), nsymbols.data(), symbols.data());
  }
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
    case ImageFormat::kSvg: return tail.find("</svg>") != std::string::npos;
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
          pls.schr(0, 0.9);
          pls.init();
          for (const auto& p : panels_) draw_panel(pls, p);
        },  // the stream's destructor (plend) finishes and closes the file
        [f](const std::filesystem::path& tmp) { return complete_image(tmp, f); });
    written.push_back(path);
  }
  return written;
}

}  // namespace awefarm::io

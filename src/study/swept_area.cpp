#include "awefarm/study/swept_area.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace awefarm::study {

namespace {

SweptAreaOverlap not_computed() {
  SweptAreaOverlap out;
  out.computed = false;
  out.swept_area = out.overlap_area = std::numeric_limits<double>::quiet_NaN();
  return out;
}

/// The swept areas of `paths`, counting only the cells whose centre satisfies `inside`.
template <class Inside>
SweptAreaOverlap swept_cells(const std::vector<std::vector<PlanePoint>>& paths, double span,
                             int resolution, const Inside& inside) {
  SweptAreaOverlap out;
  if (!(span > 0) || !std::isfinite(span) || resolution < 1) return not_computed();
  // The work is bounded before anything is allocated: the path length in spans bounds the dense
  // samples (each visits (2·reach + 1)² cells), the extent bounds the grid. An absurd orbit (a
  // failed solve far from any physical one, non-finite points) gets "not computed".
  double lo_y = std::numeric_limits<double>::infinity(), hi_y = -lo_y, lo_z = lo_y, hi_z = -lo_y;
  double samples = 0;
  for (const auto& p : paths)
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!std::isfinite(p[i][0]) || !std::isfinite(p[i][1])) return not_computed();
      if (i > 0)
        samples +=
            std::ceil(std::hypot(p[i][0] - p[i - 1][0], p[i][1] - p[i - 1][1]) / (0.1 * span));
      samples += 1;
      lo_y = std::min(lo_y, p[i][0]);
      hi_y = std::max(hi_y, p[i][0]);
      lo_z = std::min(lo_z, p[i][1]);
      hi_z = std::max(hi_z, p[i][1]);
    }
  if (!std::isfinite(lo_y)) return out;
  if (!(samples <= kSweptAreaMaxSamples)) return not_computed();
  double h = span / resolution;
  const auto cells_at = [&](double hh) {
    return (std::ceil((hi_y - lo_y + span) / hh) + 1) * (std::ceil((hi_z - lo_z + span) / hh) + 1);
  };
  if (!(cells_at(h) <= kSweptAreaMaxCells)) {
    // Coarsen the grid to the cell budget while a cell stays below half the span.
    h = std::sqrt((hi_y - lo_y + span) * (hi_z - lo_z + span) / kSweptAreaMaxCells) * 1.05;
    if (!(h <= 0.5 * span) || !(cells_at(h) <= kSweptAreaMaxCells)) return not_computed();
  }
  // Dense samples of every path (spacing ≤ span/10), so that "consecutive samples near a cell"
  // means one pass.
  std::vector<std::vector<PlanePoint>> dense(paths.size());
  for (std::size_t k = 0; k < paths.size(); ++k) {
    const auto& p = paths[k];
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (i > 0) {
        const double dy = p[i][0] - p[i - 1][0], dz = p[i][1] - p[i - 1][1];
        const int n = std::max(1, static_cast<int>(std::ceil(std::hypot(dy, dz) / (0.1 * span))));
        for (int s = 1; s < n; ++s)
          dense[k].push_back({p[i - 1][0] + dy * s / n, p[i - 1][1] + dz * s / n});
      }
      dense[k].push_back(p[i]);
    }
  }
  const double r2 = 0.25 * span * span;
  const int ny = static_cast<int>(std::ceil((hi_y - lo_y + span) / h)) + 1;
  const int nz = static_cast<int>(std::ceil((hi_z - lo_z + span) / h)) + 1;
  // Number of passes over each cell, summed over the paths.
  const std::size_t cells = static_cast<std::size_t>(ny) * nz;
  std::vector<int> covering(cells, 0), last(cells), runs(cells);
  const int reach = static_cast<int>(std::ceil(0.5 * span / h));
  for (const auto& path : dense) {
    std::fill(last.begin(), last.end(), -2);
    std::fill(runs.begin(), runs.end(), 0);
    for (int s = 0; s < static_cast<int>(path.size()); ++s) {
      const int cy = static_cast<int>(std::floor((path[s][0] - lo_y + 0.5 * span) / h));
      const int cz = static_cast<int>(std::floor((path[s][1] - lo_z + 0.5 * span) / h));
      for (int iy = std::max(0, cy - reach); iy <= std::min(ny - 1, cy + reach); ++iy)
        for (int iz = std::max(0, cz - reach); iz <= std::min(nz - 1, cz + reach); ++iz) {
          const double y = lo_y - 0.5 * span + (iy + 0.5) * h,
                       z = lo_z - 0.5 * span + (iz + 0.5) * h;
          const double d2 =
              (y - path[s][0]) * (y - path[s][0]) + (z - path[s][1]) * (z - path[s][1]);
          if (d2 > r2) continue;
          const std::size_t c = static_cast<std::size_t>(iy) * nz + iz;
          if (last[c] != s - 1) ++runs[c];  // a new pass over this cell
          last[c] = s;
        }
    }
    for (std::size_t c = 0; c < cells; ++c) covering[c] += runs[c];
  }
  for (int iy = 0; iy < ny; ++iy)
    for (int iz = 0; iz < nz; ++iz) {
      const int c = covering[static_cast<std::size_t>(iy) * nz + iz];
      if (c < 1 || !inside(lo_y - 0.5 * span + (iy + 0.5) * h, lo_z - 0.5 * span + (iz + 0.5) * h))
        continue;
      out.swept_area += h * h;
      if (c >= 2) out.overlap_area += h * h;
    }
  return out;
}

}  // namespace

SweptAreaOverlap swept_area_overlap(const std::vector<std::vector<PlanePoint>>& paths, double span,
                                    int resolution) {
  return swept_cells(paths, span, resolution, [](double, double) { return true; });
}

EllipseUse ellipse_use(const std::vector<std::vector<PlanePoint>>& paths, double span, double ry,
                       double rz, int resolution) {
  EllipseUse out;
  if (!(ry > 0) || !(rz > 0) || !std::isfinite(ry) || !std::isfinite(rz)) return out;
  out.ellipse_area = std::numbers::pi * ry * rz;
  const auto cells = swept_cells(paths, span, resolution, [&](double y, double z) {
    return (y / ry) * (y / ry) + (z / rz) * (z / rz) <= 1.0;
  });
  if (!cells.computed) return out;
  out.computed = true;
  out.swept_share = cells.swept_area / out.ellipse_area;
  out.overlap_share = cells.overlap_area / out.ellipse_area;
  return out;
}

}  // namespace awefarm::study

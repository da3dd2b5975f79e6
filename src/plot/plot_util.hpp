#pragma once
// Plot helpers shared by the figures (private to src/plot).
#include <vector>

#include "awefarm/plot/figure.hpp"

namespace awefarm::plot::detail {

/// The path (a[i], b[i]) of one node as phase-coloured polylines (reel-out blue, reel-in
/// orange), closed over the period: the last grid point is the periodic node x_N = x_0, so the
/// path starts there. `phase[i]` is 0 on reel-out, 1 on reel-in; `legend` labels both phases.
inline void phase_paths(Panel& p, const std::vector<int>& phase, const std::vector<double>& a,
                        const std::vector<double>& b, bool legend) {
  const std::size_t n = a.size();
  if (n == 0) return;
  std::vector<double> xa{a[n - 1]}, xb{b[n - 1]};
  int ph = phase[0];
  bool first_ro = true, first_ri = true;
  auto flush = [&] {
    const bool ro = ph == 0;
    std::string lg;
    if (legend && ro && first_ro) lg = "reel-out", first_ro = false;
    if (legend && !ro && first_ri) lg = "reel-in", first_ri = false;
    p.line(xa, xb, ro ? colors::kBlue : colors::kOrange, 1.6, LineStyle::kSolid, lg);
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (phase[i] != ph) {
      flush();
      xa = {xa.back()};
      xb = {xb.back()};
      ph = phase[i];
    }
    xa.push_back(a[i]);
    xb.push_back(b[i]);
  }
  flush();
}

}  // namespace awefarm::plot::detail

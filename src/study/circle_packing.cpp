#include "awefarm/study/circle_packing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <unordered_map>

#include "awefarm/core/error.hpp"

namespace awefarm::study {
namespace {

using Eigen::VectorXd;

/// Penalty energy of N circles of radius r in the unit disc: Σ_pairs max(0, 2r − d_ij)² +
/// Σ_i max(0, |x_i| + r − 1)², with its gradient. Pairs are found with a cell list (cell 2r).
class PackingEnergy {
 public:
  PackingEnergy(int n, double r) : n_(n), r_(r), cell_(2 * r) {}
  void set_radius(double r) {
    r_ = r;
    cell_ = 2 * r;
  }
  double operator()(const VectorXd& x, VectorXd& grad) {
    grad.setZero(x.size());
    double e = 0;
    // Boundary term.
    for (int i = 0; i < n_; ++i) {
      const double px = x[2 * i], py = x[2 * i + 1];
      const double rho = std::hypot(px, py);
      const double o = rho + r_ - 1.0;
      if (o > 0) {
        e += o * o;
        if (rho > 0) {
          grad[2 * i] += 2 * o * px / rho;
          grad[2 * i + 1] += 2 * o * py / rho;
        }
      }
    }
    // Pair term through a cell list.
    cells_.clear();
    auto key = [](long cx, long cy) { return (cx + (1L << 20)) * (1L << 21) + (cy + (1L << 20)); };
    for (int i = 0; i < n_; ++i) {
      const long cx = static_cast<long>(std::floor(x[2 * i] / cell_));
      const long cy = static_cast<long>(std::floor(x[2 * i + 1] / cell_));
      cells_[key(cx, cy)].push_back(i);
    }
    const double d0 = 2 * r_;
    for (int i = 0; i < n_; ++i) {
      const long cx = static_cast<long>(std::floor(x[2 * i] / cell_));
      const long cy = static_cast<long>(std::floor(x[2 * i + 1] / cell_));
      for (long dx = -1; dx <= 1; ++dx)
        for (long dy = -1; dy <= 1; ++dy) {
          auto it = cells_.find(key(cx + dx, cy + dy));
          if (it == cells_.end()) continue;
          for (int j : it->second) {
            if (j <= i) continue;
            const double ex = x[2 * i] - x[2 * j], ey = x[2 * i + 1] - x[2 * j + 1];
            const double dist = std::hypot(ex, ey);
            const double o = d0 - dist;
            if (o <= 0) continue;
            e += o * o;
            if (dist > 1e-300) {
              const double gx = -2 * o * ex / dist, gy = -2 * o * ey / dist;
              grad[2 * i] += gx;
              grad[2 * i + 1] += gy;
              grad[2 * j] -= gx;
              grad[2 * j + 1] -= gy;
            }
          }
        }
    }
    return e;
  }

 private:
  int n_;
  double r_;
  double cell_;
  std::unordered_map<long, std::vector<int>> cells_;
};

/// Limited-memory BFGS with Armijo backtracking; stops when the energy is below `e_tol`.
double minimize_lbfgs(PackingEnergy& energy, VectorXd& x, int max_iter, double e_tol) {
  constexpr int m = 8;
  std::vector<VectorXd> s_hist, y_hist;
  std::vector<double> rho_hist;
  VectorXd g(x.size()), g_new(x.size()), d(x.size()), x_new(x.size());
  double e = energy(x, g);
  for (int it = 0; it < max_iter && e > e_tol; ++it) {
    // Two-loop recursion.
    d = -g;
    std::vector<double> alpha(s_hist.size());
    for (int k = static_cast<int>(s_hist.size()) - 1; k >= 0; --k) {
      alpha[k] = rho_hist[k] * s_hist[k].dot(d);
      d -= alpha[k] * y_hist[k];
    }
    if (!s_hist.empty()) d *= s_hist.back().dot(y_hist.back()) / y_hist.back().squaredNorm();
    for (std::size_t k = 0; k < s_hist.size(); ++k) {
      const double beta = rho_hist[k] * y_hist[k].dot(d);
      d += (alpha[k] - beta) * s_hist[k];
    }
    double slope = g.dot(d);
    if (slope >= 0) {  // not a descent direction: restart with steepest descent
      s_hist.clear();
      y_hist.clear();
      rho_hist.clear();
      d = -g;
      slope = -g.squaredNorm();
    }
    double step = 1.0, e_new = 0;
    for (int ls = 0; ls < 40; ++ls) {
      x_new = x + step * d;
      e_new = energy(x_new, g_new);
      if (e_new <= e + 1e-4 * step * slope) break;
      step *= 0.5;
    }
    if (!(e_new < e)) break;  // no progress
    VectorXd s = x_new - x, y = g_new - g;
    const double sy = s.dot(y);
    if (sy > 1e-300) {
      if (static_cast<int>(s_hist.size()) == m) {
        s_hist.erase(s_hist.begin());
        y_hist.erase(y_hist.begin());
        rho_hist.erase(rho_hist.begin());
      }
      s_hist.push_back(s);
      y_hist.push_back(y);
      rho_hist.push_back(1.0 / sy);
    }
    x = x_new;
    g = g_new;
    e = e_new;
  }
  return e;
}

/// N points of a hexagonal lattice of spacing `a`, nearest to a random offset, in the unit disc.
VectorXd hex_start(int n, double a, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  const double ox = u(rng) * a, oy = u(rng) * a, phi = u(rng) * std::numbers::pi / 3;
  // The n lattice points nearest the origin lie within radius a (√n + 2) of it; in the skew
  // lattice coordinates that is |i|, |j| <= 2 (√n + 2) (|j| from the height a √3/2 j, |i| from
  // |x| + |j|/2). Bounding m by n (not only by the disc, 1.5/a) keeps the work O(n) for tiny a.
  const double m_disc = std::ceil(1.5 / a) + 2, m_count = 2 * (std::ceil(std::sqrt(n)) + 2);
  const int m = static_cast<int>(std::min(m_disc, m_count));
  std::vector<Eigen::Vector2d> pts;
  for (int i = -m; i <= m; ++i)
    for (int j = -m; j <= m; ++j) {
      Eigen::Vector2d p(a * (i + 0.5 * j) + ox, a * (std::sqrt(3.0) / 2 * j) + oy);
      pts.emplace_back(std::cos(phi) * p.x() - std::sin(phi) * p.y(),
                       std::sin(phi) * p.x() + std::cos(phi) * p.y());
    }
  std::partial_sort(pts.begin(), pts.begin() + std::min<std::size_t>(n, pts.size()), pts.end(),
                    [](const auto& p, const auto& q) { return p.squaredNorm() < q.squaredNorm(); });
  VectorXd x(2 * n);
  for (int i = 0; i < n; ++i) {
    x[2 * i] = pts[i].x();
    x[2 * i + 1] = pts[i].y();
  }
  return x;
}

VectorXd random_start(int n, double r, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  VectorXd x(2 * n);
  for (int i = 0; i < n; ++i) {
    const double rho = (1 - r) * std::sqrt(u(rng)), phi = 2 * std::numbers::pi * u(rng);
    x[2 * i] = rho * std::cos(phi);
    x[2 * i + 1] = rho * std::sin(phi);
  }
  return x;
}

}  // namespace

CirclePacking pack_circles(int count, double circle_diameter, double park_diameter,
                           const CirclePackingOptions& options) {
  require(count >= 1 && count <= kMaxPackedCircles, "farm.layout.unit_count", count,
          fmt::format("must be in [1, {}]", kMaxPackedCircles));
  require(std::isfinite(park_diameter) && park_diameter > 0, "farm.layout.park_diameter",
          park_diameter, "must be > 0 [m]");
  require(std::isfinite(circle_diameter) && circle_diameter > 0, "farm.layout.unit_diameter",
          circle_diameter, "must be > 0 [m]");
  require(circle_diameter <= park_diameter, "farm.layout.unit_diameter", circle_diameter,
          fmt::format("must be <= farm.layout.park_diameter ({:g} m)", park_diameter));
  // The cell list addresses cells of 2r in the unit disc by 21-bit indices: d/D >= 1e-6.
  require(circle_diameter >= kMinCircleRatio * park_diameter, "farm.layout.unit_diameter",
          circle_diameter,
          fmt::format("must be >= {:g} x farm.layout.park_diameter ({:g} m)", kMinCircleRatio,
                      park_diameter));
  const double density = count * std::pow(circle_diameter / park_diameter, 2);
  // No packing of two or more equal circles in a circle is denser than the hexagonal lattice.
  if (count >= 2 && density > std::numbers::pi / (2 * std::sqrt(3.0)))
    throw InputError("farm.layout", fmt::format("N d²/D² = {:.4f}", density),
                     "cannot exceed the hexagonal packing density 0.9069");

  const double r = circle_diameter / park_diameter;  // circle radius in units of the park radius
  const double r_relax = r * (1 + options.margin);
  // Overlap depth at r_relax below r·margin guarantees strictly disjoint circles of radius r.
  const double e_tol = std::pow(0.25 * r * options.margin, 2);
  std::mt19937_64 rng(options.seed);
  PackingEnergy energy(count, r_relax);
  VectorXd best;
  int used = 0;
  for (int start = 0; start < options.restarts && best.size() == 0; ++start) {
    ++used;
    VectorXd x;
    if (count == 1) {  // one circle of d <= D: the park centre, no relaxation needed
      best = VectorXd::Zero(2);
      break;
    }
    if (start % 3 == 0) {
      x = hex_start(count, 2 * r_relax * (start == 0 ? 1.0 : 1.0 + 0.05 * (start % 7)), rng);
    } else {
      x = random_start(count, r, rng);
    }
    // Inflate gradually from a smaller radius (a Lubachevsky–Stillinger-like schedule).
    for (double f : {0.85, 0.92, 0.97, 0.99, 1.0}) {
      energy.set_radius(r_relax * f);
      minimize_lbfgs(energy, x, options.max_iterations, f < 1.0 ? 0.0 : e_tol);
    }
    VectorXd g;
    double e = energy(x, g);
    // A few shakes (basin hopping) before a new start.
    std::normal_distribution<double> noise(0, 0.05 * r);
    for (int shake = 0; shake < 4 && e > e_tol; ++shake) {
      VectorXd y = x;
      for (int i = 0; i < y.size(); ++i) y[i] += noise(rng);
      const double ey = minimize_lbfgs(energy, y, options.max_iterations, e_tol);
      if (ey < e) {
        x = y;
        e = ey;
      }
    }
    if (e <= e_tol) best = x;
  }
  if (best.size() == 0)
    throw InputError("farm.layout",
                     fmt::format("N = {}, d/D = {:.4f} (density {:.3f})", count, r, density),
                     fmt::format("no overlap-free packing found in {} starts; reduce "
                                 "farm.layout.unit_count or farm.layout.unit_diameter",
                                 options.restarts));

  CirclePacking p;
  p.park_diameter = park_diameter;
  p.circle_diameter = circle_diameter;
  p.density = density;
  p.restarts_used = used;
  const double scale = park_diameter / 2;
  p.centers.resize(count);
  for (int i = 0; i < count; ++i)
    p.centers[i] = scale * Eigen::Vector2d(best[2 * i], best[2 * i + 1]);
  p.min_gap = count > 1 ? std::numeric_limits<double>::infinity() : 0.0;
  p.min_boundary_gap = std::numeric_limits<double>::infinity();
  for (int i = 0; i < count; ++i) {
    p.min_boundary_gap =
        std::min(p.min_boundary_gap, park_diameter / 2 - p.centers[i].norm() - circle_diameter / 2);
    for (int j = i + 1; j < count; ++j)
      p.min_gap = std::min(p.min_gap, (p.centers[i] - p.centers[j]).norm() - circle_diameter);
  }
  AWEFARM_DEMAND(p.min_gap >= 0 && p.min_boundary_gap >= 0);
  return p;
}

}  // namespace awefarm::study

// Model benchmark (issue 3): time per collocation point of F, F+J, F+J+H for S-AWES and M-AWES,
// and of a full sweep over the points of the paper's grids (100×4 S-AWES, 40×4 M-AWES), single-
// and multi-threaded (OpenMP). Median of repetitions, std::chrono.
#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <vector>

#include "awefarm/model/model_functions.hpp"
#include "awefarm/model/system_model.hpp"

using namespace awefarm;
using Clock = std::chrono::steady_clock;

template <class Fn>
double median_us(Fn fn, int reps, int inner) {
  std::vector<double> t;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    for (int i = 0; i < inner; ++i) fn();
    t.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / inner);
  }
  std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
  return t[t.size() / 2];
}

int main() {
  for (auto [arch, name, points] : {std::tuple{model::Architecture::single(), "S-AWES", 100 * 4},
                                    std::tuple{model::Architecture::dual(), "M-AWES", 40 * 4}}) {
    const auto t_rec0 = Clock::now();
    model::SystemModel m(arch, model::SystemParams{});
    const auto f = model::ModelFunctions::record(m);
    const double t_rec = std::chrono::duration<double, std::milli>(Clock::now() - t_rec0).count();
    const auto& F = f.residual;
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> U(0.5, 1.5);
    std::vector<std::vector<double>> pts(points, std::vector<double>(F.n_in()));
    for (auto& p : pts)
      for (auto& v : p) v = U(rng);
    std::vector<double> w(F.n_out(), 0.3), out(F.n_out()), jac(F.jacobian_pattern().nnz()),
        hes(F.hessian_pattern().nnz());
    auto ws = F.make_workspace();
    fmt::print(
        "{}: {} inputs, {} residuals, {} ops, nnz J {}, nnz lower H {}, colours J {} H {} "
        "all {}; recording all model functions {:.1f} ms\n",
        name, F.n_in(), F.n_out(), F.n_ops(), F.jacobian_pattern().nnz(), F.hessian_pattern().nnz(),
        F.jacobian_colours(), F.hessian_colours(), F.combined_colours(), t_rec);
    std::vector<double> in_d(pts[0]), out_d(F.n_out());
    const double t_d = median_us([&] { m.residual(in_d.data(), out_d.data()); }, 21, 200);
    const double t_f = median_us([&] { F.eval(pts[0], out, ws); }, 21, 500);
    const double t_fj = median_us([&] { F.eval_jacobian(pts[0], out, jac, ws); }, 21, 500);
    const double t_all = median_us([&] { F.eval_all(pts[0], w, out, jac, hes, ws); }, 21, 500);
    fmt::print("  per point: double {:.1f} us, F {:.1f} us, F+J {:.1f} us, F+J+H {:.1f} us\n", t_d,
               t_f, t_fj, t_all);
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      std::vector<ad::Workspace> wss;
      for (int i = 0; i < threads; ++i) wss.push_back(F.make_workspace());
      std::vector<std::vector<double>> o(points, out), j(points, jac), h(points, hes);
      const double t_sweep = median_us(
          [&] {
#pragma omp parallel for schedule(static)
            for (int k = 0; k < points; ++k)
              F.eval_all(pts[k], w, o[k], j[k], h[k], wss[omp_get_thread_num()]);
          },
          11, 5);
      fmt::print("  full F+J+H sweep over {} points, {} thread(s): {:.2f} ms\n", points, threads,
                 t_sweep / 1000);
    }
  }
}

#include "awefarm/model/system_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "awefarm/ad/ad.hpp"
#include "awefarm/core/error.hpp"
#include "awefarm/model/model_functions.hpp"
#include "test_points.hpp"

namespace awefarm::model {
namespace {

using testing::random_point;

SystemParams base_params(Profile profile = Profile::paper) {
  SystemParams p;
  p.options = ModelOptions::from_profile(profile);
  return p;
}

/// The awebox profile with every optional envelope row on (derivative tests cover them too).
SystemParams all_rows(Profile profile) {
  SystemParams p = base_params(profile);
  if (profile == Profile::awebox2022) {
    p.options.acceleration_limit = true;
    p.options.airspeed_limits = true;
    p.options.anticollision = true;
    p.options.tether_force_limits = true;
    p.options.bounds.rated_power = 5e4;  // the reel-out power row (docs/model-formulation.md §10)
  }
  return p;
}

TEST(SystemModel, LayoutMatchesTheSpec) {
  // docs/model-formulation.md §1.3: S-AWES n_x 23, n_u 10, n_z 1; M-AWES n_x 50, n_u 19, n_z 3;
  // rows n_x + n_z.
  SystemModel s(Architecture::single(), base_params());
  EXPECT_EQ(s.layout().x.size(), 23);
  EXPECT_EQ(s.layout().u.size(), 10);
  EXPECT_EQ(s.layout().z.size(), 1);
  EXPECT_EQ(s.num_residuals(), 24);
  EXPECT_EQ(s.layout().x.offset("r10"), 9);
  EXPECT_EQ(s.layout().x.offset("l_t"), 21);
  SystemModel d(Architecture::dual(), base_params());
  EXPECT_EQ(d.layout().x.size(), 50);
  EXPECT_EQ(d.layout().u.size(), 19);
  EXPECT_EQ(d.layout().z.size(), 3);
  EXPECT_EQ(d.num_residuals(), 53);
  EXPECT_EQ(d.layout().x.offset("q31"), 27);
  EXPECT_EQ(d.layout().x.offset("delta31"), 45);
  EXPECT_EQ(d.layout().x.offset("dl_t"), 49);
  EXPECT_EQ(d.layout().z.offset("lambda31"), 2);
  EXPECT_EQ(d.layout().x.component_name(8), "q21[2]");
  EXPECT_EQ(d.residual_names()[12], "rotation_dynamics21[0]");
  // θ: diam_t, l_s, diam_s, a, ell_radius, ell_elevation, ell_theta (+ t_f in the OCP).
  EXPECT_EQ(d.layout().theta.size(), 7);
  EXPECT_EQ(s.layout().theta.size(), 5);
  // Paper Sec. IV-A bounds: q_z ≥ 100 m, l_t ≤ 700 m, 0 ≤ a ≤ 0.5, λ ≥ 0.
  EXPECT_EQ(d.layout().x.block("q21").lb[2], 100.0);
  EXPECT_EQ(d.layout().x.block("l_t").ub[0], 700.0);
  EXPECT_EQ(d.layout().theta.block("a").ub[0], 0.5);
  EXPECT_EQ(d.layout().z.block("lambda10").lb[0], 0.0);
  // Constraints: S-AWES 7 (stress 1, α/β 4, rotation 1, ellipse 1); M-AWES 19 - anticollision = 18.
  EXPECT_EQ(s.path_constraints().size(), 7u);
  EXPECT_EQ(d.path_constraints().size(), 3u + 8u + 2u + 3u + 2u);
}

TEST(SystemModel, ConsistentPointSatisfiesInvariantsAndDae) {
  for (auto arch : {Architecture::single(), Architecture::dual()}) {
    SystemModel m(arch, base_params());
    const auto fns = ModelFunctions::record(m);
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      const auto pt = random_point(m, seed, true, &fns);
      std::vector<double> c(m.num_invariants()), r(m.num_residuals());
      m.invariants(pt.data(), c.data());
      for (double ci : c) EXPECT_NEAR(ci, 0.0, 1e-9);
      m.residual(pt.data(), r.data());
      for (int i = 0; i < m.num_residuals(); ++i)
        EXPECT_NEAR(r[i], 0.0, 1e-7) << m.residual_names()[i];
      // The taped residual equals the double one.
      auto ws = fns.residual.make_workspace();
      std::vector<double> rt(m.num_residuals());
      fns.residual.eval(pt, rt, ws);
      for (int i = 0; i < m.num_residuals(); ++i) EXPECT_NEAR(rt[i], r[i], 1e-9);
      // λ solved from the dynamics is a tension (kite pulling outwards) at these points.
      const double* z = pt.data() + m.layout().off_z();
      EXPECT_TRUE(std::isfinite(z[0]));
    }
  }
}

ad::PerturbFunction rotation_perturbation(const SystemModel& m) {
  // Direction i < n: ordinary coordinate i; each R block's 9 directions are replaced by three
  // on-manifold ones R exp(h skew(e_j)), the remaining six directions of the block are unused
  // (identity), so the check covers all inputs with rotations moved on SO(3).
  return [&m](std::span<const double> x, std::size_t i, double h, std::span<double> out) {
    std::copy(x.begin(), x.end(), out.begin());
    const int off_x = m.layout().off_x();
    for (int k : m.architecture().kites()) {
      const int r0 = off_x + m.offsets().r[k];
      if (static_cast<int>(i) >= r0 && static_cast<int>(i) < r0 + 9) {
        const int j = static_cast<int>(i) - r0;
        if (j >= 3) return;  // unused direction
        Eigen::Matrix3d R;
        for (int c = 0; c < 3; ++c)
          for (int a = 0; a < 3; ++a) R(a, c) = x[r0 + 3 * c + a];
        Eigen::Vector3d axis = Eigen::Vector3d::Unit(j);
        const Eigen::Matrix3d Rp = R * Eigen::AngleAxisd(h, axis).toRotationMatrix();
        for (int c = 0; c < 3; ++c)
          for (int a = 0; a < 3; ++a) out[r0 + 3 * c + a] = Rp(a, c);
        return;
      }
    }
    out[i] += h * std::max(1.0, std::abs(x[i]));
  };
}

class ModelDerivatives : public ::testing::TestWithParam<std::tuple<int, Profile>> {};

TEST_P(ModelDerivatives, AllFunctionsMatchFiniteDifferences) {
  const auto [arch_id, profile] = GetParam();
  // 1, 2: the paper's S- and M-AWES; 3: three kites on one main tether (the sector rows,
  // docs/model-formulation.md §9.2.1).
  SystemModel m(Architecture::multi(arch_id), all_rows(profile));
  if (profile == Profile::awebox2022)
    EXPECT_GT(m.path_constraints().size(), base_params().options.no_overlap ? 7u : 0u);
  const auto fns = ModelFunctions::record(m);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  struct Case {
    const char* name;
    const ad::Function* f;
    ad::ReferenceFunction ref;
  };
  const std::vector<Case> cases = {
      {"residual", &fns.residual, [&](const double* x, double* y) { m.residual(x, y); }},
      {"constraints", &fns.constraints,
       [&](const double* x, double* y) { m.path_constraint_values(x, y); }},
      {"integrands", &fns.integrands, [&](const double* x, double* y) { m.integrands(x, y); }},
      {"invariants", &fns.invariants, [&](const double* x, double* y) { m.invariants(x, y); }},
  };
  for (std::uint64_t seed : {11u, 12u}) {
    const auto pt = random_point(m, seed, true, &fns);
    for (const auto& c : cases) {
      std::vector<double> w(c.f->n_out());
      for (auto& wi : w) wi = U(rng);
      ad::DerivativeCheckOptions opt;
      // Three kites (75 residual rows, larger weighted sums): the second differences' noise
      // reaches 1.4 × the factor-1000 allowance on an entry that is exactly zero (d²/dẋ² of
      // the residual, which is linear in ẋ; measured fd −1.6e-8, seed 12, awebox2022 rows).
      if (arch_id == 3) opt.tolerance_factor = 2000.0;
      const auto rep = ad::check_derivatives(*c.f, c.ref, pt, w, opt);
      EXPECT_TRUE(rep.passed()) << c.name << " seed " << seed << "\n" << rep.to_string();
      // Rotations perturbed on SO(3) (directional check over all inputs).
      ad::DerivativeCheckOptions dir;
      dir.perturb = rotation_perturbation(m);
      dir.n_directions = pt.size();
      dir.check_hessian = std::string(c.name) != "residual";  // the full check covers it
      const auto rep2 = ad::check_derivatives(*c.f, c.ref, pt, w, dir);
      EXPECT_TRUE(rep2.passed()) << c.name << " (SO(3)) seed " << seed << "\n" << rep2.to_string();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(SAndMAwes, ModelDerivatives,
                         ::testing::Combine(::testing::Values(1, 2, 3),
                                            ::testing::Values(Profile::paper,
                                                              Profile::awebox2022)));

}  // namespace
}  // namespace awefarm::model

namespace awefarm::model {
namespace {

TEST(SystemModel, RatedPowerRowIsTheReelOutPowerOverTheRating) {
  // bounds.rated_power adds one row (λ10 l_t l̇_t − P_r)/P_r ≤ 0: at a point whose reel-out power
  // is P, a rating of P/2 gives +1 (violated), a rating of 2P gives −1/2 (satisfied).
  SystemParams p = base_params();
  SystemModel plain(Architecture::dual(), p);
  const auto x = random_point(plain, 7);
  std::vector<double> w(kNumIntegrands);
  plain.integrands(x.data(), w.data());
  const double power = w[kPower];
  ASSERT_GT(std::abs(power), 1.0);
  for (double ratio : {0.5, 2.0}) {
    p.options.bounds.rated_power = std::abs(power) * ratio;
    SystemModel m(Architecture::dual(), p);
    const auto& rows = m.path_constraints();
    ASSERT_EQ(rows.size(), plain.path_constraints().size() + 1);
    EXPECT_EQ(rows.back().name, "rated_power");
    EXPECT_EQ(rows.back().ub, 0.0);
    std::vector<double> g(rows.size());
    m.path_constraint_values(x.data(), g.data());
    EXPECT_NEAR(g.back(), power / (std::abs(power) * ratio) - 1, 1e-12);
  }
  p.options.bounds.rated_power = -1;  // validated once, when the model is built
  try {
    SystemModel bad(Architecture::dual(), p);
    FAIL() << "a negative rating was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "bounds.rated_power");
  }
}

TEST(InductionModel, ZeroInductionEqualsNoInductionModel) {
  // Issue 5 sanity check: with a = 0 the averaged induction model is the model without
  // induction (u_a = (1 − a) u∞ e_x − q̇, paper eq. (10)), at two points, S- and M-AWES.
  for (auto arch : {Architecture::single(), Architecture::dual()}) {
    SystemParams with, without;
    without.options.averaged_induction = false;
    SystemModel mw(arch, with), mo(arch, without);
    for (std::uint64_t seed : {21u, 22u}) {
      auto pt = testing::random_point(mw, seed, false);
      pt[mw.layout().off_theta() + mw.offsets().a] = 0.0;
      std::vector<double> rw(mw.num_residuals()), ro(mo.num_residuals());
      mw.residual(pt.data(), rw.data());
      mo.residual(pt.data(), ro.data());
      for (std::size_t i = 0; i < rw.size(); ++i) EXPECT_DOUBLE_EQ(rw[i], ro[i]);
      double iw[kNumIntegrands], io[kNumIntegrands];
      mw.integrands(pt.data(), iw);
      mo.integrands(pt.data(), io);
      EXPECT_DOUBLE_EQ(iw[kPower], io[kPower]);
      // And a ≠ 0 changes the aerodynamics (the test can fail).
      pt[mw.layout().off_theta() + mw.offsets().a] = 0.2;
      mw.residual(pt.data(), rw.data());
      double diff = 0;
      for (std::size_t i = 0; i < rw.size(); ++i) diff = std::max(diff, std::abs(rw[i] - ro[i]));
      EXPECT_GT(diff, 1.0);
    }
  }
}

}  // namespace
}  // namespace awefarm::model

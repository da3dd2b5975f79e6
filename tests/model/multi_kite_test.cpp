// N kites on one main tether (docs/model-formulation.md §1.1, §9.2.1): the tree, the layout and
// the sector rows at hand-placed points.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "awefarm/core/error.hpp"
#include "awefarm/model/architecture.hpp"
#include "awefarm/model/flight_cylinder.hpp"
#include "awefarm/model/system_model.hpp"
#include "test_points.hpp"

namespace awefarm::model {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(MultiKite, TreeIsAStarOnTheJuncture) {
  EXPECT_EQ(Architecture::multi(1).num_nodes(), 2);  // the S-AWES tree itself
  EXPECT_EQ(Architecture::multi(2).node_labels(), Architecture::dual().node_labels());
  const auto a = Architecture::multi(5);
  EXPECT_EQ(a.num_nodes(), 7);
  EXPECT_EQ(a.num_kites(), 5);
  for (int k = 2; k < 7; ++k) {
    EXPECT_EQ(a.parent(k), 1);
    EXPECT_TRUE(a.is_kite(k));
  }
  EXPECT_EQ(a.label(6), "61");
  EXPECT_EQ(a.name(), "M-AWES (5 kites)");
  EXPECT_EQ(Architecture::multi(2).name(), "M-AWES");
  EXPECT_EQ(Architecture::multi(6).num_kites(), 6);
}

TEST(MultiKite, KiteCountOutsideOneToSixIsRefusedWithTheKey) {
  for (int n : {0, 7, -1}) {
    try {
      (void)Architecture::multi(n);
      ADD_FAILURE() << n;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "system.kites");
      EXPECT_EQ(e.value(), std::to_string(n));
    }
  }
  EXPECT_THROW((void)Architecture::of(ArchitectureKind::dual, 3), InputError);
  EXPECT_THROW((void)Architecture::of(ArchitectureKind::single, 2), InputError);
  EXPECT_EQ(Architecture::of(ArchitectureKind::dual, 2).num_kites(), 2);
  EXPECT_EQ(Architecture::of(ArchitectureKind::dual, 0).num_kites(), 2);
  EXPECT_EQ(architecture_kind_from_string("multi", "system.architecture"), ArchitectureKind::multi);
}

TEST(MultiKite, LayoutAndRowsOfThreeKites) {
  // Per kite q, dq, ω, R, δ (21 states), the juncture q, dq (6), l_t, dl_t: n_x = 6 + 21 N + 2;
  // n_u = 9 N + 1; one λ per segment. Rows (paper profile): stress N + 1, α/β and rotation 5 N,
  // cylinder N + 1 (kites and juncture), sectors 3 N.
  SystemParams p;
  SystemModel m(Architecture::multi(3), p);
  EXPECT_EQ(m.layout().x.size(), 6 + 21 * 3 + 2);
  EXPECT_EQ(m.layout().u.size(), 28);
  EXPECT_EQ(m.layout().z.size(), 4);
  EXPECT_EQ(m.num_residuals(), 71 + 4);
  EXPECT_EQ(m.path_constraints().size(), 4u + 15u + 4u + 9u);
  int lo = 0, hi = 0, out = 0;
  for (const auto& c : m.path_constraints()) {
    EXPECT_FALSE(c.name.starts_with("no_overlap")) << c.name;  // the pair's rows are for N = 2
    lo += c.name.starts_with("sector_lo") && c.phase == ConstraintPhase::reel_out;
    hi += c.name.starts_with("sector_hi") && c.phase == ConstraintPhase::reel_out;
    out += c.name.starts_with("sector_out") && c.phase == ConstraintPhase::reel_in;
  }
  EXPECT_EQ(lo, 3);
  EXPECT_EQ(hi, 3);
  EXPECT_EQ(out, 3);
  // Dropped reel-in rule: no outside rows.
  p.options.no_overlap_reel_in = NoOverlapReelIn::dropped;
  EXPECT_EQ(SystemModel(Architecture::multi(3), p).path_constraints().size(), 4u + 15u + 4u + 6u);
  // Two kites keep the paper's two half-plane rows.
  SystemModel d(Architecture::multi(2), SystemParams{});
  int pair = 0;
  for (const auto& c : d.path_constraints()) {
    pair += c.name.starts_with("no_overlap");
    EXPECT_FALSE(c.name.starts_with("sector")) << c.name;
  }
  EXPECT_EQ(pair, 2);
}

/// The value of path row `name` of `m` at point `pt`.
double row(const SystemModel& m, const std::vector<double>& pt, const std::string& name) {
  std::vector<double> g(m.path_constraints().size());
  m.path_constraint_values(pt.data(), g.data());
  for (std::size_t c = 0; c < g.size(); ++c)
    if (m.path_constraints()[c].name == name) return g[c];
  ADD_FAILURE() << "no row " << name;
  return 0;
}

TEST(MultiKite, SectorRowsAtHandPlacedPoints) {
  // Three kites, φ0 = 0.3 rad, θe = 40°. A point at ellipse-frame polar (r, α) has
  // h(p, φ) = ẑ cos φ − ŷ sin φ = r sin(α − φ): g_lo = r sin(α − φ_i)/l_s,
  // g_hi = r sin(φ_{i+1} − α)/l_s with φ_i = φ0 + 2πi/3 and the scale l_s = 20 m (the hint).
  SystemParams p;
  const SystemModel m(Architecture::multi(3), p);
  const auto& o = m.offsets();
  auto pt = testing::random_point(m, 5, false);
  const auto& L = m.layout();
  const double phi0 = 0.3, te = 40 * kPi / 180, ls = m.hints().l_s, w = 2 * kPi / 3;
  pt[L.off_theta() + o.phi0] = phi0;
  pt[L.off_theta() + o.elevation] = te;
  // Place kite i (node i + 2) at (r, α) on the plane 350 m along the cylinder axis.
  const auto place = [&](int i, double r, double alpha) {
    const double yh = r * std::cos(alpha), zh = r * std::sin(alpha), c = 350;
    const double q[3] = {c * std::cos(te) - zh * std::sin(te), yh,
                         c * std::sin(te) + zh * std::cos(te)};
    for (int d = 0; d < 3; ++d) pt[L.off_x() + o.q[i + 2] + d] = q[d];
    const auto cp = cylinder_point(q[0], q[1], q[2], te);  // the frame itself, independently
    EXPECT_NEAR(cp.y, yh, 1e-9);
    EXPECT_NEAR(cp.z, zh, 1e-9);
  };
  const double r = 12;
  // Kite 0 in the middle of its sector, kite 1 on its second edge, kite 2 opposite its sector.
  place(0, r, phi0 + w / 2);
  place(1, r, phi0 + 2 * w);
  place(2, r, phi0 + 2 * w + w / 2 + kPi);
  const double s = r * std::sin(w / 2) / ls;
  EXPECT_NEAR(row(m, pt, "sector_lo21"), s, 1e-12);
  EXPECT_NEAR(row(m, pt, "sector_hi21"), s, 1e-12);
  // Inside: the reel-in row is positive (violated), min(s, s) − ε/2.
  EXPECT_NEAR(row(m, pt, "sector_out21"), s - 0.5 * kSectorSmoothing, 1e-12);
  // On the second edge of sector 1: g_hi = 0, g_lo = r sin(2π/3)/l_s; the reel-in row is
  // −ε²/(4 g_lo) to leading order, i.e. feasible on both phases.
  const double lo1 = r * std::sin(w) / ls;
  EXPECT_NEAR(row(m, pt, "sector_lo31"), lo1, 1e-12);
  EXPECT_NEAR(row(m, pt, "sector_hi31"), 0.0, 1e-12);
  const double out1 = row(m, pt, "sector_out31");
  EXPECT_LT(out1, 0.0);
  EXPECT_NEAR(out1, -kSectorSmoothing * kSectorSmoothing / (4 * lo1), 1e-9);
  // Opposite the middle of its sector: both half-plane rows −r sin(π/3)/l_s < 0 (reel-out
  // infeasible), the reel-in row their minimum minus ε/2.
  EXPECT_NEAR(row(m, pt, "sector_lo41"), -s, 1e-12);
  EXPECT_NEAR(row(m, pt, "sector_hi41"), -s, 1e-12);
  EXPECT_NEAR(row(m, pt, "sector_out41"), -s - 0.5 * kSectorSmoothing, 1e-12);
  // A point in the next sector (α = φ_1 + w/4 for kite 0): g_lo = r sin(5w/4) > 0,
  // g_hi = r sin(−w/4) < 0: outside, the reel-in row ≈ g_hi.
  place(0, r, phi0 + w + w / 4);
  EXPECT_NEAR(row(m, pt, "sector_lo21"), r * std::sin(5 * w / 4) / ls, 1e-12);
  EXPECT_NEAR(row(m, pt, "sector_hi21"), -r * std::sin(w / 4) / ls, 1e-12);
  EXPECT_LT(row(m, pt, "sector_out21"), -r * std::sin(w / 4) / ls + 1e-6);
}

TEST(MultiKite, TwoKiteRowsAreThePapersHalfPlane) {
  // For N = 2 the sector pair of a kite collapses to one row: sector_rows(p, φ0, 0, 2) gives
  // lower = upper = h(p, φ0) and for kite 1 both −h(p, φ0): the paper's h_no,2 and −h_no,3.
  const CylinderPoint<double> p{3.0, -7.0};
  const double phi0 = 0.8;
  const auto s0 = sector_rows(p, phi0, 0, 2), s1 = sector_rows(p, phi0, 1, 2);
  const double h = -7.0 * std::cos(phi0) - 3.0 * std::sin(phi0);
  EXPECT_NEAR(s0.lower, h, 1e-12);
  EXPECT_NEAR(s0.upper, h, 1e-12);
  EXPECT_NEAR(s1.lower, -h, 1e-12);
  EXPECT_NEAR(s1.upper, -h, 1e-12);
}

}  // namespace
}  // namespace awefarm::model

// Designs of `awefarm study` and the distance to Table I (docs/study.md), against hand counts
// and hand-computed distances.
#include "awefarm/study/study_design.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "awefarm/core/error.hpp"
#include "awefarm/study/paper_cases.hpp"

namespace {
using namespace awefarm::study;

TEST(StudyDesign, FullFactorialIsEveryCombinationOnce) {
  const std::vector<Factor> f = {{"a.x", {"1", "2"}}, {"b.y", {"true", "false", "\"s\""}}};
  const auto pts = expand_design(DesignKind::kFull, f);
  ASSERT_EQ(pts.size(), 6u);
  EXPECT_EQ(design_size(DesignKind::kFull, f), 6.0);
  std::set<std::vector<std::pair<std::string, std::string>>> seen;
  for (const auto& p : pts) {
    ASSERT_EQ(p.settings.size(), 2u);
    EXPECT_EQ(p.settings[0].first, "a.x");
    seen.insert(p.settings);
  }
  EXPECT_EQ(seen.size(), 6u);
  // The last factor varies fastest.
  EXPECT_EQ(pts[0].settings[1].second, "true");
  EXPECT_EQ(pts[1].settings[1].second, "false");
  EXPECT_EQ(pts[3].settings[0].second, "2");
}

TEST(StudyDesign, OneAtATimeIsTheBasePlusEachLevelAlone) {
  const std::vector<Factor> f = {{"a.x", {"1", "2"}}, {"b.y", {"3", "4", "5"}}};
  const auto pts = expand_design(DesignKind::kOneAtATime, f);
  ASSERT_EQ(pts.size(), 6u);
  EXPECT_EQ(design_size(DesignKind::kOneAtATime, f), 6.0);
  EXPECT_TRUE(pts[0].settings.empty()) << "the base";
  for (std::size_t i = 1; i < pts.size(); ++i) EXPECT_EQ(pts[i].settings.size(), 1u);
  // Given points: kept in order, a repeated point once.
  const std::vector<DesignPoint> given = {
      {{{"a.x", "1"}, {"b.y", "3"}}}, {{{"b.y", "3"}, {"a.x", "1"}}}, {{{"a.x", "2"}}}};
  EXPECT_EQ(expand_design(DesignKind::kPoints, {}, given).size(), 2u);
  EXPECT_THROW(design_kind_from_string("latin", "study.design"), awefarm::InputError);
}

CaseResult paper_result(char l) {
  const auto& p = paper_row(l);
  return {l, true, p.induction, p.radius, p.power_density, p.power_kw, 40.0};
}

TEST(StudyDesign, DistanceToTableIByHand) {
  std::vector<CaseResult> all;
  for (const auto& r : paper_table()) all.push_back(paper_result(r.label));
  EXPECT_NEAR(table_distance(all), 0.0, 1e-15) << "the paper's own values";
  // B with twice the power density and P̄, R as printed, a off by 0.1, θe = 50°:
  // ln²2 + ln²2 + 0 + (0.1/0.05)² + (10/5)² = 2 ln²2 + 8.
  CaseResult b = paper_result('B');
  b.power_density *= 2;
  b.power_kw *= 2;
  b.induction += 0.1;
  b.elevation_deg = 50;
  EXPECT_NEAR(table_distance_term(b), 2 * std::log(2.0) * std::log(2.0) + 8, 1e-12);
  // E: R is fixed (no R term) and has no θe term.
  CaseResult e = paper_result('E');
  e.radius *= 3;
  e.elevation_deg = 70;
  EXPECT_NEAR(table_distance_term(e), 0.0, 1e-15);
  e.converged = false;
  EXPECT_TRUE(std::isinf(table_distance({paper_result('A'), e})));
}

}  // namespace

#include "awefarm/io/result_check.hpp"

#include <fmt/format.h>

#include <string>
#include <vector>

#include "awefarm/core/error.hpp"

namespace awefarm::io {
namespace {
using nlohmann::json;

/// The checks of one document, each failure naming the file and the member's path.
class Checker {
 public:
  Checker(const json& doc, std::filesystem::path file) : doc_(doc), file_(std::move(file)) {}

  void schema(const std::string& want) const {
    const json s = member(doc_, "schema");
    if (!s.is_string() || s.get<std::string>() != want)
      fail(
          "schema", s,
          fmt::format("must be \"{}\" (a {} written by awefarm)", want, file_.filename().string()));
  }
  /// o[key] must be an array; returns it (empty on failure, which throws).
  const json& array(const json& o, const std::string& path, const char* key) const {
    const json& v = ref(o, key);
    if (!v.is_array()) fail(path + key, v, "must be an array");
    return v;
  }
  void number(const json& o, const std::string& path, const char* key, bool nullable) const {
    const json& v = ref(o, key);
    if (v.is_number() || (nullable && v.is_null())) return;
    fail(path + key, v, nullable ? "must be a number or null" : "must be a number");
  }
  /// Every member of o[key] (an object) a number or null.
  void numbers_or_null(const json& o, const std::string& path, const char* key) const {
    const json& v = ref(o, key);
    if (!v.is_object()) fail(path + key, v, "must be an object of numbers");
    for (const auto& [k, x] : v.items())
      if (!x.is_number() && !x.is_null()) fail(path + key + "." + k, x, "must be a number or null");
  }
  void boolean(const json& o, const std::string& path, const char* key) const {
    const json& v = ref(o, key);
    if (!v.is_boolean()) fail(path + key, v, "must be true or false");
  }

 public:
  static const json& field(const json& o, const char* key) { return ref(o, key); }

 private:
  static json member(const json& o, const char* key) {
    if (!o.is_object()) return json();
    const auto it = o.find(key);
    return it == o.end() ? json() : *it;
  }
  static const json& ref(const json& o, const char* key) {  // null if absent (never inserts)
    static const json none;
    if (!o.is_object()) return none;
    const auto it = o.find(key);
    return it == o.end() ? none : *it;
  }
  [[noreturn]] void fail(const std::string& path, const json& v, const std::string& rule) const {
    const std::string shown = v.is_null() ? "null (or missing)" : v.dump().substr(0, 60);
    throw InputError(file_.string(), fmt::format("{} = {}", path, shown), rule);
  }
  const json& doc_;
  std::filesystem::path file_;
};

}  // namespace

void check_result_document(const json& doc, const std::filesystem::path& file) {
  const Checker c(doc, file);
  const std::string name = file.filename().string();
  if (name == "table.json") {
    c.schema("awefarm.table/1");
    const auto& rows = c.array(doc, "", "rows");
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto& r = rows[i];
      const std::string at = fmt::format("rows[{}].", i);
      c.boolean(r, at, "succeeded");
      for (const char* k : {"a", "R_m", "PD_MW_per_km2", "P_kW"})
        c.number(Checker::field(r, "paper"), at + "paper.", k, false);
      if (Checker::field(r, "succeeded").get<bool>())
        for (const char* k : {"a", "R_m", "PD_MW_per_km2", "P_kW", "theta_e_deg", "period_s"})
          c.number(Checker::field(r, "ours"), at + "ours.", k, false);
    }
  } else if (name == "pareto.json") {
    c.schema("awefarm.pareto/1");
    c.number(doc, "", "seed_radius_m", false);
    c.number(doc, "", "power_gain", false);
    c.number(doc, "", "power_density_loss", false);
    const auto& pts = c.array(doc, "", "points");
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const std::string at = fmt::format("points[{}].", i);
      c.boolean(pts[i], at, "seed");
      c.boolean(pts[i], at, "converged");
      for (const char* k : {"radius_m", "power_density_MW_per_km2", "power_per_wing_area_kW_per_m2",
                            "average_power_kW", "elevation_deg", "induction_factor",
                            "max_ellipse_ratio", "iterations", "solve_time_s"})
        c.number(pts[i], at, k, false);
    }
  } else if (name == "study.json") {
    c.schema("awefarm.study/1");
    const auto& runs = c.array(doc, "", "runs");
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const std::string at = fmt::format("runs[{}].", i);
      c.number(runs[i], at, "point", false);
      c.numbers_or_null(runs[i], at, "quantities");
    }
    const auto& pts = c.array(doc, "", "points");
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const std::string at = fmt::format("points[{}].", i);
      c.number(pts[i], at, "point", false);
      if (pts[i].is_object() && pts[i].contains("distance")) c.number(pts[i], at, "distance", true);
    }
  } else if (name == "powercurve.json") {
    c.schema("awefarm.powercurve/1");
    const auto& pts = c.array(doc, "", "points");
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const std::string at = fmt::format("points[{}].", i);
      c.number(pts[i], at, "wind_speed_m_per_s", false);
      c.boolean(pts[i], at, "converged");
      for (const char* k : {"average_power_kW", "power_density_MW_per_km2", "induction_factor",
                            "elevation_deg", "radius_m", "period_s", "max_tether_force_N",
                            "max_tether_stress_MPa", "max_airspeed_m_per_s"})
        c.number(pts[i], at, k, !Checker::field(pts[i], "converged").get<bool>());
    }
  }
}

}  // namespace awefarm::io

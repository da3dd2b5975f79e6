// The results page of `awefarm report` in headless Chromium (docs/figures.md, "The results
// page"), from file:// with no network: every kind of result folder gives a page that loads with
// no console error, holds one 3-D path per kite and the expected time series, and whose time
// slider, moved by the page's own script (#selftest), moves the drawn tethers to the kites'
// positions at that time; screenshots at 760 and 1400 px are not blank.
//
// Fixtures on coarse grids, generated once for the whole file: case B (M-AWES) and case A
// (S-AWES) on 10 intervals, a farm, and the synthetic table, sweep, power curve and study of
// tests/plot/report_fixture.hpp (their pages are drawn from the documents alone).
#include <gtest/gtest.h>
#include <png.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <string>

#include "apps/cli_test_util.hpp"
#include "plot/report_fixture.hpp"
#include "temp_dir.hpp"

namespace awefarm::testing {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

/// Chromium with the flags of a network-less, first-run-free headless browser and a fresh
/// profile per call.
std::string chromium(const fs::path& profile) {
  return std::string(AWEFARM_CHROMIUM) +
         " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
         " --disable-background-networking --disable-component-update --disable-sync"
         " --hide-scrollbars --force-device-scale-factor=1 --user-data-dir=" +
         profile.string();
}

struct Loaded {
  int exit_code = -1;
  json selftest;       ///< what the page's #selftest wrote
  std::string log;     ///< Chromium's stderr (console messages)
  double seconds = 0;  ///< wall time of the load, Chromium's start included
};

/// Loads `html#selftest` and returns what the page's self-test wrote into the DOM.
Loaded load(const fs::path& html, const fs::path& work) {
  static int n = 0;
  const fs::path profile = work / ("profile" + std::to_string(++n));
  const fs::path dom = work / ("dom" + std::to_string(n) + ".html");
  const fs::path log = work / ("log" + std::to_string(n) + ".txt");
  const std::string cmd = chromium(profile) +
                          " --enable-logging=stderr --v=0 --virtual-time-budget=30000"
                          " --dump-dom 'file://" +
                          html.string() + "#selftest' > " + dom.string() + " 2> " + log.string();
  const auto t0 = std::chrono::steady_clock::now();
  Loaded r;
  r.exit_code = std::system(cmd.c_str());
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.log = slurp(log);
  const std::string d = slurp(dom);
  std::smatch m;
  if (std::regex_search(d, m, std::regex(R"re(<pre id="selftest">([^<]*)</pre>)re"))) {
    std::string text = m[1];
    for (const auto& [from, to] : {std::pair{"&quot;", "\""}, std::pair{"&lt;", "<"},
                                   std::pair{"&gt;", ">"}, std::pair{"&amp;", "&"}})
      for (std::size_t p = 0; (p = text.find(from, p)) != std::string::npos; p += 1)
        text.replace(p, std::string(from).size(), to);
    r.selftest = json::parse(text, nullptr, false);
  }
  return r;
}

/// Share of the screenshot's pixels that are not (nearly) white, and whether it has colour.
struct Ink {
  double share = 0;
  int colours = 0;  ///< distinct colours, quantised to 4 bits per channel
};
Ink ink(const fs::path& png_file) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  Ink r;
  if (!png_image_begin_read_from_file(&img, png_file.c_str())) return r;
  img.format = PNG_FORMAT_RGB;
  std::vector<png_byte> buf(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, buf.data(), 0, nullptr)) return r;
  std::set<int> colours;
  long dark = 0;
  const long n = static_cast<long>(img.width) * img.height;
  for (long i = 0; i < n; ++i) {
    const int R = buf[3 * i], G = buf[3 * i + 1], B = buf[3 * i + 2];
    if (R < 235 || G < 235 || B < 235) ++dark;
    colours.insert((R >> 4) << 8 | (G >> 4) << 4 | (B >> 4));
  }
  r.share = n ? static_cast<double>(dark) / n : 0;
  r.colours = static_cast<int>(colours.size());
  return r;
}

class ReportPage : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = temp_dir("awefarm_report_page");
    fs::remove_all(root_);
    fs::create_directories(root_);
    // A failure here must fail the test (gtest reports a test whose suite set-up failed as
    // skipped): it is recorded and asserted by the test.
    const auto solve = [](const std::string& args) {
      const auto r = run_cli(args);
      if (r.exit_code != 0)
        setup_error_ += args + " -> exit " + std::to_string(r.exit_code) + "\n" + r.out;
    };
    solve("case B --intervals 10 --quiet --out " + (root_ / "mawes").string());
    solve("case A --intervals 10 --quiet --out " + (root_ / "sawes").string());
    solve("farm --quiet --out " + (root_ / "farm").string());
    // case B's solve as the dynamics slacks' fallback reports it: a first stage whose objective
    // (the slack penalty) is 1e6 times the others' (measured: up to 7.3e6 against at most 24).
    if (setup_error_.empty()) {
      fs::create_directories(root_ / "fallback");
      json sol = json::parse(slurp(root_ / "mawes" / "solution.json"));
      json slacks = sol["convergence"][0];
      slacks["stage"] = "fallback coarse slacks";
      for (auto& it : slacks["iterations"]) it["objective"] = it["objective"].get<double>() * 1e6;
      sol["convergence"].insert(sol["convergence"].begin(), slacks);
      std::ofstream(root_ / "fallback" / "solution.json") << sol.dump();
    }
    write_synthetic_results(root_ / "table");
    // A sweep, a power curve and a study folder of their own (the documents the report reads).
    fs::create_directories(root_ / "pareto");
    fs::copy(root_ / "table" / "sweep" / "pareto.json", root_ / "pareto" / "pareto.json");
    write_synthetic_powercurve(root_ / "powercurve");
    write_synthetic_study(root_ / "study");
    // One folder holding several kinds.
    fs::create_directories(root_ / "all");
    for (const char* k : {"mawes", "sawes", "farm", "pareto", "powercurve", "study"})
      fs::copy(root_ / k, root_ / "all" / k, fs::copy_options::recursive);
    for (const char* k :
         {"mawes", "sawes", "fallback", "farm", "table", "pareto", "powercurve", "study", "all"}) {
      solve(std::string("report --quiet ") + (root_ / k).string());
    }
  }
  static inline fs::path root_;
  static inline std::string setup_error_;  ///< what failed while the fixtures were made
};

void expect_clean(const Loaded& r, const char* kind) {
  EXPECT_EQ(r.exit_code, 0) << kind;
  ASSERT_TRUE(r.selftest.is_object()) << kind << ": no #selftest result in the DOM\n" << r.log;
  EXPECT_TRUE(r.selftest["errors"].empty()) << kind << ": " << r.selftest["errors"].dump();
  // Chromium logs every console message on stderr; none may be an error.
  for (const char* bad : {"Uncaught", "ERROR:CONSOLE", "console.error"})
    EXPECT_EQ(r.log.find(bad), std::string::npos) << kind << ": " << r.log;
  std::printf("[measured] %s page: loaded in %.2f s (headless Chromium, its start included)\n",
              kind, r.seconds);
}

// One test (ctest runs every test in its own process, and the fixtures are made once per
// process): its parts below.
void pages_load_without_console_errors(const fs::path& root_);
void orbit_pages(const fs::path& root_);
void several_kinds(const fs::path& root_);
void screenshots(const fs::path& root_);

TEST_F(ReportPage, EveryKindOfPageLoadsDrawsAndAnimates) {
  if (std::string(AWEFARM_CHROMIUM).empty())
    GTEST_FAIL() << "chromium not found (scripts/setup.sh)";
  ASSERT_TRUE(setup_error_.empty()) << "making the fixtures failed:\n" << setup_error_;
  {
    SCOPED_TRACE("every kind of page loads without console errors");
    pages_load_without_console_errors(root_);
  }
  {
    SCOPED_TRACE("the orbit pages: one path per kite, the series, the slider");
    orbit_pages(root_);
  }
  {
    SCOPED_TRACE("a folder of several kinds");
    several_kinds(root_);
  }
  {
    SCOPED_TRACE("screenshots at 760 and 1400 px");
    screenshots(root_);
  }
}

fs::path page(const fs::path& root, const char* kind) { return root / kind / "report.html"; }

void pages_load_without_console_errors(const fs::path& root_) {
  const auto page = [&](const char* k) { return awefarm::testing::page(root_, k); };
  for (const char* kind : {"farm", "table", "pareto", "powercurve", "study"}) {
    const auto r = load(page(kind), root_);
    expect_clean(r, kind);
    EXPECT_GT(r.selftest.value("plots", 0), 0) << kind << ": nothing drawn";
    std::printf("[measured] %s page: %.2f MB\n", kind, fs::file_size(page(kind)) / 1e6);
  }
}

void orbit_pages(const fs::path& root_) {
  const auto page = [&](const char* k) { return awefarm::testing::page(root_, k); };
  for (const auto& [kind, kites] : {std::pair{"mawes", 2}, std::pair{"sawes", 1}}) {
    const auto r = load(page(kind), root_);
    expect_clean(r, kind);
    std::printf("[measured] %s page: %.2f MB\n", kind, fs::file_size(page(kind)) / 1e6);
    ASSERT_EQ(r.selftest["solutions"].size(), 1u) << kind;
    const json& s = r.selftest["solutions"][0];
    EXPECT_EQ(s["kites"], kites) << kind;
    EXPECT_EQ(s["kite_traces"], kites) << kind << ": one 3-D path per kite";
    const auto series = s["series"].get<std::vector<std::string>>();
    for (const char* q :
         {"airspeed", "alpha", "beta", "CL", "CD", "roll", "pitch", "omega_x", "aileron",
          "aileron_rate", "tether_force", "tether_stress", "tether_length", "tether_speed",
          "tether_acceleration", "power", "induction_a"})
      EXPECT_NE(std::find(series.begin(), series.end(), q), series.end()) << kind << ": " << q;
    EXPECT_GT(s["slider_index"].get<int>(), 0) << kind;
    EXPECT_TRUE(s["tether_moved"].get<bool>()) << kind << ": the slider did not move the tethers";
    EXPECT_TRUE(s["tether_at_slider"].get<bool>())
        << kind << ": the tethers are not drawn at the kites' positions of the slider's time";
    // One legend entry per line: the reel panels' main tether is the force panel's segment.
    for (const auto& [group, names] : s["legends"].items()) {
      const auto v = names.get<std::vector<std::string>>();
      EXPECT_EQ(std::set<std::string>(v.begin(), v.end()).size(), v.size())
          << kind << ", " << group << ": " << names.dump();
    }
    ASSERT_TRUE(s["legends"].contains("Tether")) << kind;
    EXPECT_EQ(s["legends"]["Tether"].size(), s["segments"].get<std::size_t>())
        << kind << ": " << s["legends"]["Tether"].dump();
    // Without an outlying stage the objective axis holds every iterate.
    ASSERT_EQ(s["convergence"].size(), 1u) << kind;
    const json& c = s["convergence"][0];
    EXPECT_TRUE(c["off_scale"].empty()) << kind << ": " << c.dump();
    EXPECT_LE(c["objective_range"][0].get<double>(), c["objective_min"].get<double>()) << kind;
    EXPECT_GE(c["objective_range"][1].get<double>(), c["objective_max"].get<double>()) << kind;
  }
  // The fallback's penalty stage runs off the objective axis, named; the other stages fill it.
  const auto r = load(page("fallback"), root_);
  expect_clean(r, "fallback");
  ASSERT_EQ(r.selftest["solutions"].size(), 1u);
  const json& c = r.selftest["solutions"][0]["convergence"][0];
  EXPECT_EQ(c["off_scale"], json::array({"fallback coarse slacks"})) << c.dump();
  const double lo = c["objective_range"][0], hi = c["objective_range"][1];
  EXPECT_LT(hi, 1e-3 * c["objective_max"].get<double>()) << c.dump();
  EXPECT_LE(lo, c["objective_min"].get<double>()) << c.dump();
  EXPECT_GT(hi, lo);
  EXPECT_FALSE(fs::exists(root_ / "fallback" / "report_figures"))
      << "a page without print figures leaves no figure folder";
}

void several_kinds(const fs::path& root_) {
  const auto page = [&](const char* k) { return awefarm::testing::page(root_, k); };
  const auto r = load(page("all"), root_);
  expect_clean(r, "all");
  EXPECT_EQ(r.selftest["solutions"].size(), 2u);  // the sweep's and the curve's points not shown
  const std::string html = slurp(page("all"));
  for (const char* id : {"\"farms\"", "\"pareto\"", "\"powercurves\"", "\"studies\""})
    EXPECT_NE(html.find(id), std::string::npos) << id;
  // Self-contained: no script, style or image from elsewhere (every script is inline).
  EXPECT_EQ(html.find("<script src="), std::string::npos);
  EXPECT_EQ(html.find("<link "), std::string::npos);
  EXPECT_EQ(html.find("<img "), std::string::npos);
  std::printf("[measured] several-kinds page: %.2f MB, loaded in %.2f s\n",
              fs::file_size(page("all")) / 1e6, r.seconds);
}

void screenshots(const fs::path& root_) {
  const auto page = [&](const char* k) { return awefarm::testing::page(root_, k); };
  for (const int w : {760, 1400}) {
    const fs::path shot = root_ / ("mawes_" + std::to_string(w) + ".png");
    const std::string cmd = chromium(root_ / ("shot" + std::to_string(w))) +
                            " --virtual-time-budget=30000 --window-size=" + std::to_string(w) +
                            ",1400 --screenshot=" + shot.string() + " 'file://" +
                            page("mawes").string() + "' > /dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const Ink k = ink(shot);
    std::printf("[measured] screenshot %s: %.1f %% ink, %d colours\n", shot.c_str(), 100 * k.share,
                k.colours);
    EXPECT_GT(k.share, 0.05) << shot << " is (nearly) blank";
    EXPECT_GT(k.colours, 50) << shot << " has no drawing in colour";
  }
}

}  // namespace
}  // namespace awefarm::testing

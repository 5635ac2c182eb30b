// report.html in a real browser: headless Chromium (Debian's chromium) driven over WebDriver
// (chromium-driver) opens the reports from disk, as a user would. The screenshots are kept in
// VANTAGE_BROWSER_OUTPUT (the build tree).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>

#include "report_fixture.hpp"
#include "sanitizers.hpp"
#include "vantage/common/file_io.hpp"
#include "vantage/controller/closed_loop.hpp"
#include "vantage/controller/report.hpp"
#include "vantage/controller/results.hpp"
#include "webdriver.hpp"

namespace vantage::controller {
namespace {

namespace fs = std::filesystem;

fs::path output_dir(const std::string& name) {
  const fs::path dir = fs::path(VANTAGE_BROWSER_OUTPUT) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Pixels of a screenshot by kind: the page's white background, the viewer's frontier green
// (0x00ff00 lit, no red or blue), the unobserved points' red, and everything else drawn.
struct PixelCounts {
  std::size_t total = 0, background = 0, frontier = 0, unobserved = 0, other = 0;
  std::size_t matching = 0;  // pixels `match` accepts
  double fraction(std::size_t n) const { return static_cast<double>(n) / total; }
};

template <class Match>
PixelCounts count_pixels(const fs::path& png, Match&& match) {
  int w = 0, h = 0;
  const std::vector<Rgb8> pixels = read_png_rgb8(png, w, h);
  PixelCounts c;
  c.total = pixels.size();
  for (const Rgb8& p : pixels) {
    const int r = p[0], g = p[1], b = p[2];
    if (r > 245 && g > 245 && b > 245) {
      ++c.background;
    } else if (r < 30 && b < 30 && g > 100) {
      ++c.frontier;
    } else if (r > 180 && g < 60 && b < 60) {
      ++c.unobserved;
    } else {
      ++c.other;
    }
    if (match(r, g, b)) ++c.matching;
  }
  return c;
}
PixelCounts count_pixels(const fs::path& png) {
  return count_pixels(png, [](int, int, int) { return false; });
}

class Page {
 public:
  Page(const fs::path& out, const fs::path& report)
      : out_(out), driver_(out / "chromedriver.log", 1280, 1100) {
    driver_.navigate("file://" + fs::absolute(report).string());
    // The viewer decodes the data and draws its first frame.
    const bool ready = testing::eventually(
        [&] {
          const YAML::Node v = driver_.execute(
              "return window.vantageViewer ? JSON.stringify(window.vantageViewer) : '';");
          if (v.as<std::string>().empty()) return false;
          state_ = YAML::Load(v.as<std::string>());
          return true;
        },
        60.0 * testing::kSanitizerSlowdown);
    EXPECT_TRUE(ready) << "the viewer never finished";
    EXPECT_TRUE(state_["ready"] && state_["ready"].as<bool>())
        << (state_["error"] ? state_["error"].as<std::string>() : std::string("not ready"));
    canvas_ = driver_.find("#viewer canvas");
  }
  const YAML::Node& state() const { return state_; }
  testing::WebDriver& driver() { return driver_; }
  fs::path screenshot(const std::string& name) {
    const fs::path file = out_ / (name + ".png");
    write_file_atomically(file, driver_.screenshot_png(canvas_));
    return file;
  }
  void click(const std::string& css) { driver_.click(driver_.find(css)); }
  // Console messages at error level since the page opened.
  std::vector<std::string> console_errors() {
    std::vector<std::string> errors;
    for (const auto& [level, message] : driver_.console())
      if (level == "SEVERE") errors.push_back(message);
    return errors;
  }

 private:
  fs::path out_;
  testing::WebDriver driver_;
  YAML::Node state_;
  std::string canvas_;
};

// A reduced run's report: no console error, a map drawn in the surface colours and the frontier's
// green, the metrics table as metrics.json has it, and toggles that take layers away and back.
TEST(ReportBrowserTest, AReducedRunsReportShowsItsMapAndFigures) {
  const fs::path out = output_dir("reduced_run");
  const fs::path dir = out / "results";
  write_results(dir, run_closed_loop(load_run_config("tests/controller/data/reduced_simenv1.yaml",
                                                     {"limits.max_iterations=60"})));
  Page page(out, dir / "report.html");
  std::cout << "viewer: " << YAML::Dump(page.state()) << "\n";
  EXPECT_GT(page.state()["surface_triangles"].as<int>(), 0);
  EXPECT_GT(page.state()["view_targets"].as<int>(), 0);

  const PixelCounts all = count_pixels(page.screenshot("map"));
  EXPECT_GT(all.fraction(all.frontier), 0.01);
  EXPECT_GT(all.fraction(all.unobserved), 0.01);
  EXPECT_GT(all.fraction(all.other), 0.01);  // the surface, in the scene's colours
  EXPECT_GT(all.fraction(all.background), 0.01);

  page.click("#toggle-frontier");
  const PixelCounts no_frontier = count_pixels(page.screenshot("map_without_frontier"));
  EXPECT_LT(no_frontier.frontier, all.frontier / 20);
  page.click("#toggle-unobserved");
  const PixelCounts surface_only = count_pixels(page.screenshot("map_surface_only"));
  EXPECT_LT(surface_only.unobserved, all.unobserved / 20);
  EXPECT_GT(surface_only.fraction(surface_only.other), 0.05);
  page.click("#toggle-frontier");
  page.click("#toggle-unobserved");
  const PixelCounts again = count_pixels(page.screenshot("map_again"));
  EXPECT_EQ(again.frontier, all.frontier);
  EXPECT_EQ(again.unobserved, all.unobserved);

  // The table, row by row, against the file: numbers to the 6 digits shown.
  const YAML::Node rows =
      YAML::Load(page.driver()
                     .execute("return JSON.stringify(Array.from(document.querySelectorAll("
                              "'#metrics tr[data-key]')).map(r => [r.dataset.key, "
                              "r.querySelector('td').textContent]));")
                     .as<std::string>());
  std::map<std::string, std::string> shown;
  for (const YAML::Node& r : rows) shown[r[0].as<std::string>()] = r[1].as<std::string>();
  const YAML::Node metrics = YAML::LoadFile((dir / "metrics.json").string());
  std::size_t compared = 0;
  for (const auto& kv : metrics) {
    const std::string key = kv.first.as<std::string>();
    if (kv.second.IsMap()) {
      for (const auto& sub : kv.second) {
        const std::string k = key + "." + sub.first.as<std::string>();
        ASSERT_TRUE(shown.count(k)) << k;
        EXPECT_NEAR(std::stod(shown[k]), sub.second.as<double>(),
                    1e-5 * std::abs(sub.second.as<double>()) + 1e-12)
            << k;
        ++compared;
      }
      continue;
    }
    ASSERT_TRUE(shown.count(key)) << key;
    const std::string& text = kv.second.Scalar();
    if (kv.second.Tag() == "!" || text == "true" || text == "false") {
      EXPECT_EQ(shown[key], text) << key;
    } else {
      const double v = std::stod(text);
      EXPECT_NEAR(std::stod(shown[key]), v, 1e-5 * std::abs(v) + 1e-12) << key;
    }
    ++compared;
  }
  EXPECT_EQ(compared, shown.size());
  const std::vector<std::string> errors = page.console_errors();
  EXPECT_TRUE(errors.empty()) << errors.front();
}

// An object run's models each have their colour and their toggle.
TEST(ReportBrowserTest, ObjectModelsHaveTheirColourAndToggle) {
  const fs::path out = output_dir("object_run");
  const fs::path dir = out / "results";
  testing::write_synthetic_object_run(dir);
  write_run_report(dir);
  Page page(out, dir / "report.html");
  EXPECT_EQ(page.state()["objects"].as<int>(), 1);
  // The first object colour, #1f77b4, lit: blue well above red and green.
  auto object_blue = [](int r, int g, int b) { return b > r + 60 && b > g + 25 && r < 120; };
  const PixelCounts all = count_pixels(page.screenshot("objects"), object_blue);
  EXPECT_GT(all.fraction(all.matching), 0.005);
  EXPECT_GT(all.fraction(all.frontier), 0.005);
  page.click("#toggle-object-" + std::to_string(testing::kSyntheticObjectId));
  const PixelCounts hidden = count_pixels(page.screenshot("objects_hidden"), object_blue);
  EXPECT_LT(hidden.matching, all.matching / 20);
  // The swatch beside the toggle shows the model's colour.
  EXPECT_EQ(page.driver()
                .execute("return getComputedStyle(document.querySelector("
                         "'[data-object-swatch]')).backgroundColor;")
                .as<std::string>(),
            "rgb(31, 119, 180)");
  const std::vector<std::string> errors = page.console_errors();
  EXPECT_TRUE(errors.empty()) << errors.front();
}

}  // namespace
}  // namespace vantage::controller

// `ascentopt report` and `--report` end to end, and the page as a browser
// shows it: Debian's headless Chromium (installed by scripts/install_deps.sh)
// loads the report from disk; the test requires no console message, every
// image decoded, and a screenshot that is not blank.
#include <gtest/gtest.h>
#include <png.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <set>

#include "tests/support/test_paths.hpp"

namespace {
using namespace ascentopt::testing;
namespace fs = std::filesystem;

bool have_chromium() { return std::system("command -v chromium >/dev/null 2>&1") == 0; }

// CI installs chromium; a machine without it skips, CI fails.
#define REQUIRE_CHROMIUM()                                                                       \
  do {                                                                                           \
    if (!have_chromium()) {                                                                      \
      if (const char* ci = std::getenv("CI"); ci && std::string(ci) == "true")                   \
        FAIL() << "chromium is not installed (scripts/install_deps.sh installs it)";             \
      GTEST_SKIP() << "chromium is not installed";                                               \
    }                                                                                            \
  } while (false)

struct Shell {
  int code;
  std::string out, err;
};

// Runs CMD with stdout and stderr to files of the scratch folder.
Shell shell(const std::string& cmd, const std::string& tag) {
  const std::string out = scratch_path(tag + ".out").string(), err = scratch_path(tag + ".err").string();
  const int status = std::system((cmd + " >" + out + " 2>" + err).c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(out), read_text(err)};
}

std::string chromium(const std::string& tag) {
  return fmt::format("timeout 120 chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --no-first-run "
                     "--user-data-dir={} --enable-logging=stderr --v=0 ",
                     scratch_path(tag + "-profile").string());
}

// What a script in the loaded page finds: how many images, how many decoded.
std::string images_in_browser(const std::string& page, const std::string& tag, std::string* console) {
  const std::string probe = scratch_path(tag + "-probe.html").string();
  std::string html = read_text(page);
  const auto body = html.rfind("</body>");
  html.insert(body == std::string::npos ? html.size() : body,
              "<script>window.addEventListener('load', function () {"
              " var imgs = Array.from(document.images);"
              " var ok = imgs.filter(function (i) { return i.complete && i.naturalWidth > 0; }).length;"
              " document.body.setAttribute('data-check', 'images=' + imgs.length + ' decoded=' + ok); });</script>");
  std::ofstream(probe) << html;
  const Shell s = shell(chromium(tag) + "--virtual-time-budget=10000 --dump-dom file://" + probe, tag + "-dom");
  EXPECT_EQ(s.code, 0) << s.err;
  if (console) {
    console->clear();
    std::istringstream lines(s.err);
    for (std::string line; std::getline(lines, line);)
      if (line.find(":CONSOLE") != std::string::npos) *console += line + "\n";
  }
  const auto at = s.out.find("data-check=\"");
  if (at == std::string::npos) return "no check attribute";
  return s.out.substr(at + 12, s.out.find('"', at + 12) - at - 12);
}

struct Pixels {
  int width = 0, height = 0;
  double non_white = 0;  // share of pixels that are not (near) white
  std::size_t colours = 0;
};

Pixels read_png(const std::string& path) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) return {};
  image.format = PNG_FORMAT_RGB;
  std::vector<png_byte> rgb(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, rgb.data(), 0, nullptr)) return {};
  Pixels p{static_cast<int>(image.width), static_cast<int>(image.height)};
  std::set<unsigned> colours;
  std::size_t non_white = 0;
  for (std::size_t i = 0; i + 2 < rgb.size(); i += 3) {
    if (rgb[i] < 240 || rgb[i + 1] < 240 || rgb[i + 2] < 240) ++non_white;
    colours.insert(unsigned(rgb[i] >> 4) << 8 | unsigned(rgb[i + 1] >> 4) << 4 | unsigned(rgb[i + 2] >> 4));
  }
  p.non_white = static_cast<double>(non_white) / (static_cast<double>(rgb.size()) / 3.0);
  p.colours = colours.size();
  return p;
}

TEST(ReportCommand, SimulateWritesTheReportAndReportRewritesIt) {
  const std::string dir = scratch_path("delta2").string();
  const CommandResult r = run("simulate " + source_path("configs/delta2.yaml") + " --out " + dir + " --report");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("report: " + dir + "/report.html"), std::string::npos) << r.output;
  ASSERT_TRUE(fs::exists(dir + "/report.html"));
  const std::string elsewhere = scratch_path("pages").string() + "/delta2.html";
  const CommandResult again = run("report " + dir + " --out " + elsewhere);
  EXPECT_EQ(again.code, 0) << again.output;
  EXPECT_EQ(read_text(elsewhere), read_text(dir + "/report.html"));  // the folder alone decides the page
  EXPECT_FALSE(fs::exists(elsewhere + ".tmp"));
}

TEST(ReportCommand, UnusableInputIsAUsageError) {
  const CommandResult missing = run("report /nonexistent/run");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.output.find("/nonexistent/run: not a folder"), std::string::npos) << missing.output;
  const std::string empty = scratch_path("empty").string();
  fs::create_directories(empty);
  const CommandResult none = run("report " + empty);
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.output.find("no summary.json or comparison.json"), std::string::npos) << none.output;
  EXPECT_FALSE(fs::exists(empty + "/report.html"));
  std::ofstream(empty + "/summary.json") << "{ not json";
  const CommandResult broken = run("report " + empty);
  EXPECT_EQ(broken.code, 2);
  EXPECT_NE(broken.output.find("summary.json: not valid JSON"), std::string::npos) << broken.output;
  EXPECT_FALSE(fs::exists(empty + "/report.html"));
  const CommandResult no_out = run("simulate " + source_path("configs/delta2.yaml") + " --report");
  EXPECT_EQ(no_out.code, 2);
  EXPECT_NE(no_out.output.find("--report requires --out"), std::string::npos) << no_out.output;
  const CommandResult folder = run("report " + empty + " --out " + empty);
  EXPECT_EQ(folder.code, 2);
  EXPECT_NE(folder.output.find("is a folder"), std::string::npos) << folder.output;
}

TEST(ReportInBrowser, TheFlightReportRendersWholeInChromium) {
  REQUIRE_CHROMIUM();
  const std::string dir = scratch_path("browser").string();
  const CommandResult r = run("simulate " + source_path("configs/apollo11.yaml") + " --out " + dir + " --report");
  ASSERT_EQ(r.code, 0) << r.output;
  std::string console;
  EXPECT_EQ(images_in_browser(dir + "/report.html", "flight", &console), "images=18 decoded=18");
  EXPECT_EQ(console, "") << "console messages while loading the page";
  const std::string shot = scratch_path("flight.png").string();
  const Shell s = shell(chromium("flight-shot") + "--window-size=1280,7000 --screenshot=" + shot + " file://" + dir +
                            "/report.html",
                        "flight-shot");
  ASSERT_EQ(s.code, 0) << s.err;
  const Pixels p = read_png(shot);
  EXPECT_EQ(p.width, 1280);
  EXPECT_EQ(p.height, 7000);
  std::printf("screenshot: %.1f %% non-white, %zu colours\n", 100 * p.non_white, p.colours);
  // The whole page, tables and the 18 plots (7000 px at 1280 wide): a blank
  // or unstyled-error page is nearly all white and has a handful of colours
  // (the broken-page test below measures one); the report measured 7 %
  // non-white and 542 colours (4 bits a channel).
  EXPECT_GT(p.non_white, 0.03);
  EXPECT_GT(p.colours, 50u);
}

TEST(ReportInBrowser, TheChecksSeeABrokenImageAndABlankPage) {
  REQUIRE_CHROMIUM();
  // The same checks on pages that are wrong, so that they can fail.
  const std::string page = scratch_path("broken.html").string();
  std::ofstream(page) << "<!DOCTYPE html><html><body><p>x</p><img alt=\"a\" src=\"data:image/svg+xml;base64,PHN2Zz4=\">"
                         "<img alt=\"b\" src=\"data:image/svg+xml;base64,bm90IGFuIGltYWdl\"></body></html>";
  std::string console;
  EXPECT_EQ(images_in_browser(page, "broken", &console), "images=2 decoded=0");
  const std::string noisy = scratch_path("noisy.html").string();
  std::ofstream(noisy) << "<!DOCTYPE html><html><body><script>console.error('boom')</script></body></html>";
  (void)images_in_browser(noisy, "noisy", &console);
  EXPECT_NE(console.find("boom"), std::string::npos) << console;
  const std::string shot = scratch_path("blank.png").string();
  const Shell s = shell(chromium("blank-shot") + "--window-size=800,600 --screenshot=" + shot + " file://" + noisy, "blank-shot");
  ASSERT_EQ(s.code, 0) << s.err;
  const Pixels p = read_png(shot);
  std::printf("blank page: %.2f %% non-white, %zu colours\n", 100 * p.non_white, p.colours);
  EXPECT_LT(p.non_white, 0.03);
  EXPECT_LT(p.colours, 50u);
}

}  // namespace

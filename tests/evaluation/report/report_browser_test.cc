// Opens report.html in headless Chromium and reads back what the page's check
// script recorded (broken images, script errors) from the dumped DOM.
#include <regex>

#include "tests/evaluation/report/report_fixture.h"

namespace vl {
namespace {

namespace fs = std::filesystem;

class ReportBrowserTest : public testing::ReportFixture {
 protected:
  void SetUp() override {
    chromium_ = FindTool("chromium", "");
    if (chromium_.empty()) {
      GTEST_SKIP() << "chromium is not installed (Debian chromium)";
    }
    ReportFixture::SetUp();
  }

  // The check element's status and text after loading `page`.
  std::pair<std::string, std::string> Check(const fs::path& page) {
    const fs::path profile = dir_ / "chromium-profile";
    fs::create_directories(profile);
    ProcessOptions po;
    po.argv = {chromium_.string(),
               "--headless",
               "--no-sandbox",
               "--disable-gpu",
               "--disable-background-networking",
               "--disable-component-update",
               "--disable-sync",
               "--no-first-run",
               "--user-data-dir=" + profile.string(),
               "--virtual-time-budget=5000",
               "--dump-dom",
               "file://" + page.string()};
    po.log_file = dir_ / "dom.html";
    const ProcessResult r = RunProcess(po);
    EXPECT_TRUE(r.ok()) << r.Describe();
    const std::string dom = ReadFile(po.log_file);
    std::smatch m;
    if (!std::regex_search(dom, m,
                           std::regex("<pre id=\"vl-check\" data-status=\""
                                      "([a-z]+)\">([^<]*)</pre>"))) {
      ADD_FAILURE() << "no check element in the DOM:\n" << dom.substr(0, 2000);
      return {};
    }
    return {m[1], m[2]};
  }

  fs::path chromium_;
};

TEST_F(ReportBrowserTest, EveryImageRendersWithoutScriptErrors) {
  const ReportOutput out = Render();
  ASSERT_GT(out.figures, 0);
  const auto [status, text] = Check(out.html);
  EXPECT_EQ(status, "ok") << text;
  EXPECT_EQ(text,
            "images=" + std::to_string(out.figures) + " broken=0 errors=0");
}

// A run's own page (its trajectory, height, error over time and latency).
TEST_F(ReportBrowserTest, RunPageRendersEveryImage) {
  const ReportOutput out = Render();
  ASSERT_GT(out.run_figures, 0);
  const RunResult& run = results_.runs.front();
  const auto [status, text] =
      Check(dir_ / "out" / "report" / "runs" / (run.id + ".html"));
  EXPECT_EQ(status, "ok") << text;
  EXPECT_EQ(text, "images=4 broken=0 errors=0");
}

// methods: [vl, colmap, file: ...]: the peer's and a file method's series
// beside vl's, every figure still renders.
TEST_F(ReportBrowserTest, WithPeerAndFileMethodsEveryImageRenders) {
  for (RunResult& run : results_.runs) {
    PeerResult peer;
    peer.peer = "colmap";
    peer.status = RunStatus::kOk;
    peer.errors = run.errors;
    peer.files.errors_csv = run.files.errors_csv;
    run.peer = peer;
    for (const char* name : {"orb", "dso"}) {
      MethodResult m;
      m.name = name;
      m.status = RunStatus::kOk;
      m.errors = run.raw;
      m.files.errors_csv = run.files.raw_errors_csv;
      m.median_ratio = 0.5;
      run.methods.push_back(m);
    }
  }
  const ReportOutput out = Render();
  ASSERT_GT(out.figures, 0);
  const auto [status, text] = Check(out.html);
  EXPECT_EQ(status, "ok") << text;
  EXPECT_EQ(text,
            "images=" + std::to_string(out.figures) + " broken=0 errors=0");
  EXPECT_NE(ReadFile(out.html).find("Other methods"), std::string::npos);
}

TEST_F(ReportBrowserTest, BrokenImageIsCaught) {
  const ReportOutput out = Render();
  std::string html = ReadFile(out.html);
  html.replace(html.find("<h1>"), 4,
               "<img alt=\"broken\" src=\"data:image/png;base64,AAAA\"><h1>");
  const fs::path broken = dir_ / "out" / "broken.html";
  WriteFileAtomic(broken, html);
  const auto [status, text] = Check(broken);
  EXPECT_EQ(status, "fail") << text;
  EXPECT_NE(text.find("broken=1"), std::string::npos) << text;
}

}  // namespace
}  // namespace vl

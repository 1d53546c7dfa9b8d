// The README quotes what `cairn demo` and `cairn graph-demo` print; these tests run both with their
// defaults and keep the README within stated margins of a fresh run. The demo: frames and keyframes
// exactly, ATE and RPE within 10 % relative. Long: the whole 240-frame demo (rendering and both
// nodes over DDS).

#include <filesystem>
#include <optional>
#include <regex>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "common/cli_runner.h"
#include "common/test_data.h"

namespace cairn {
namespace {

namespace fs = std::filesystem;

struct DemoFigures {
  int frames = 0;
  int keyframes = 0;
  double ate_m = 0;
  double rpe_m = 0;
  double rpe_deg = 0;
};

// The first line of `text` of the form
// "demo: 240 frames, 21 keyframes, ATE rmse 0.0361 m, RPE 0.0297 m / 1.257 deg per s, ...".
std::optional<DemoFigures> FindDemoSummary(const std::string& text) {
  static const std::regex line(
      R"(demo: (\d+) frames, (\d+) keyframes, ATE rmse ([0-9.]+) m, RPE ([0-9.]+) m / ([0-9.]+) deg per s)");
  std::smatch m;
  if (!std::regex_search(text, m, line)) return std::nullopt;
  return DemoFigures{std::stoi(m[1]), std::stoi(m[2]), std::stod(m[3]), std::stod(m[4]),
                     std::stod(m[5])};
}

TEST(ReadmeDemo, QuotedFiguresMatchAFreshRun) {
  const std::string readme = test::ReadAll(fs::path(CAIRN_SOURCE_DIR) / "README.md");
  const std::optional<DemoFigures> quoted = FindDemoSummary(readme);
  ASSERT_TRUE(quoted) << "README.md quotes no `demo: N frames, ...` line";

  const fs::path dir = test::TempDir("readme_demo");
  // A domain of this process in 201..232, apart from the 1..200 of the other node tests, so that
  // test runs of several checkouts on one machine do not hear each other.
  const int domain = 201 + static_cast<int>(::getpid() % 32);
  const test::RunResult r = test::RunCairn(
      "demo --domain " + std::to_string(domain) + " --out " + test::Quote((dir / "demo").string()),
      dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::optional<DemoFigures> run = FindDemoSummary(r.output);
  ASSERT_TRUE(run) << r.output;

  EXPECT_EQ(run->frames, quoted->frames);
  EXPECT_EQ(run->keyframes, quoted->keyframes);
  EXPECT_NEAR(run->ate_m, quoted->ate_m, 0.10 * quoted->ate_m) << "README.md's ATE is stale";
  EXPECT_NEAR(run->rpe_m, quoted->rpe_m, 0.10 * quoted->rpe_m) << "README.md's RPE is stale";
  EXPECT_NEAR(run->rpe_deg, quoted->rpe_deg, 0.10 * quoted->rpe_deg) << "README.md's RPE is stale";
}

// The README's `cairn graph-demo` row quotes the line it prints: "ATE RMSE: 0.0712 m optimised,
// 3.5955 m dead reckoning"; the run must agree within 5 % relative.
TEST(ReadmeDemo, QuotedGraphDemoFiguresMatchAFreshRun) {
  static const std::regex line(R"(ATE RMSE: ([0-9.]+) m optimised, ([0-9.]+) m dead reckoning)");
  const std::string readme = test::ReadAll(fs::path(CAIRN_SOURCE_DIR) / "README.md");
  std::smatch quoted;
  ASSERT_TRUE(std::regex_search(readme, quoted, line)) << "README.md quotes no graph-demo ATE";
  const fs::path dir = test::TempDir("readme_graph_demo");
  const test::RunResult r =
      test::RunCairn("graph-demo --out " + test::Quote((dir / "out").string()), dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::smatch run;
  ASSERT_TRUE(std::regex_search(r.output, run, line)) << r.output;
  EXPECT_NEAR(std::stod(run[1]), std::stod(quoted[1]), 0.05 * std::stod(quoted[1]));
  EXPECT_NEAR(std::stod(run[2]), std::stod(quoted[2]), 0.05 * std::stod(quoted[2]));
}

}  // namespace
}  // namespace cairn

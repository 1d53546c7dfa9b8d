// The split into two programs (docs/programs.md): `cairn` runs the graph tools without loading
// OpenCV and hands the sensor commands to `cairn-sensor` beside it.

#include <cstdio>
#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/cli_runner.h"

namespace cairn {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

std::string CommandOutput(const std::string& command) {
  std::string output;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return output;
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0) output.append(buffer, n);
  ::pclose(pipe);
  return output;
}

TEST(Programs, CairnNeedsNoOpenCvLibrary) {
  const std::string needed = CommandOutput("ldd " + test::Quote(CAIRN_BINARY) + " 2>&1");
  ASSERT_THAT(needed, HasSubstr("libc.so"));  // ldd ran
  EXPECT_THAT(needed, Not(HasSubstr("opencv"))) << needed;
}

TEST(Programs, SensorCommandsRunThroughCairn) {
  const test::RunResult r =
      test::RunCairn("synth --help", std::filesystem::path(::testing::TempDir()));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--sensor"));
}

}  // namespace
}  // namespace cairn

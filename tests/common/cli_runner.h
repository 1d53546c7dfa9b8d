#pragma once
// Running the built `cairn` binary (CAIRN_BINARY) from tests, output captured.

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace cairn::test {

struct RunResult {
  int exit_code = -1;  // -1 when the process did not exit normally (e.g. a crash)
  std::string output;  // stdout and stderr
};

inline std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') {
      q += "'\\''";
    } else {
      q += c;
    }
  }
  return q + "'";
}

inline std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Runs `cairn ARGS` with stdout and stderr into DIR/output.txt (so not a terminal); `environment`
// (e.g. "NAME=value") is set for that run only.
inline RunResult RunCairn(const std::string& args, const std::filesystem::path& dir,
                          const std::string& environment = "") {
  const std::filesystem::path out = dir / "output.txt";
  const std::string command = (environment.empty() ? "" : "env " + environment + " ") +
                              Quote(CAIRN_BINARY) + " " + args + " > " + Quote(out.string()) +
                              " 2>&1 < /dev/null";
  const int status = std::system(command.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.output = ReadAll(out);
  return r;
}

// Checks that `path` is a plausible self-contained SVG document with drawn paths.
inline void ExpectSvg(const std::filesystem::path& path) {
  using ::testing::HasSubstr;
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  const std::string svg = ReadAll(path);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_THAT(svg, HasSubstr("<svg xmlns=\"http://www.w3.org/2000/svg\""));
  EXPECT_THAT(svg, HasSubstr("<path d=\"M"));
  EXPECT_THAT(svg, HasSubstr("</svg>"));
  EXPECT_EQ(svg.find("href"), std::string::npos);  // no external assets
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  // Tags are balanced (a crude well-formedness check: every '<' has its '>').
  std::size_t open = 0, close = 0;
  for (char c : svg) {
    open += c == '<';
    close += c == '>';
  }
  EXPECT_EQ(open, close);
}

}  // namespace cairn::test

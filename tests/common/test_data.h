#pragma once
// Locating the shared public datasets (../shared/datasets beside the checkout). They are never
// copied into the project: tests that need them skip with a clear message when they are absent.

#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace cairn::test {

inline std::filesystem::path SharedDatasets() {
  if (const char* env = std::getenv("CAIRN_SHARED_DATASETS")) return env;
  return CAIRN_SHARED_DATASETS_DIR;
}

// Path of a file below the shared datasets folder ("posegraph/3d/sphere2500.g2o").
inline std::filesystem::path SharedFile(const std::string& relative) {
  return SharedDatasets() / relative;
}

inline std::filesystem::path TempDir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() /
             ("cairn_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace cairn::test

// Skips the current test when a shared dataset file is missing.
#define CAIRN_REQUIRE_SHARED(relative)                                                      \
  do {                                                                                      \
    if (!std::filesystem::exists(::cairn::test::SharedFile(relative)))                      \
      GTEST_SKIP() << "shared dataset " << (relative) << " not found under "                \
                   << ::cairn::test::SharedDatasets()                                       \
                   << " (set CAIRN_SHARED_DATASETS or place ../shared/datasets beside the " \
                      "checkout)";                                                          \
  } while (0)

// The backend node's configuration file (ReadBackendNodeOptions) and `cairn node backend`'s
// handling of a bad one: errors name the file and the key, and the process exits non-zero.

#include <fstream>

#include <gmock/gmock.h>

#include "cairn/nodes/backend_node.h"
#include "common/cli_runner.h"
#include "nodes/backend_process.h"

namespace cairn::nodes {
namespace {

using ::testing::HasSubstr;

std::filesystem::path Write(const std::filesystem::path& dir, const std::string& name,
                            const std::string& text) {
  const std::filesystem::path file = dir / name;
  std::ofstream(file) << text;
  return file;
}

TEST(BackendNodeConfigFile, EveryKeyIsRead) {
  const test::TempDir dir;
  const auto file = Write(dir.path(), "node.json", R"({
    "domain": 17, "robot": 2, "topic_suffix": "_x", "cyclone_config": "<General/>",
    "frontend": {},
    "backend": {"name": "b", "store": "g.db", "synchronous": "full", "status_period_ms": 50,
                "warn_period_ms": 0, "max_batch": 8, "store_poses_every": 3, "local_hops": 2,
                "local_max_vertices": 16, "local_max_iterations": 4, "threads": 2,
                "function_tolerance": 1e-9}})");
  const BackendNodeOptions o = ReadBackendNodeOptions(file);
  EXPECT_EQ(o.node.domain, 17u);
  EXPECT_EQ(o.node.robot, 2);
  EXPECT_EQ(o.node.Topic("rt/cairn/status"), "rt/cairn/status_x");
  EXPECT_EQ(o.node.cyclone_config, "<General/>");
  EXPECT_EQ(o.name, "b");
  EXPECT_EQ(o.service.store_file, "g.db");
  EXPECT_EQ(o.service.store.synchronous, GraphStoreOptions::Synchronous::kFull);
  EXPECT_EQ(o.status_period.count(), 50);
  EXPECT_EQ(o.warn_period.count(), 0);
  EXPECT_EQ(o.max_batch, 8u);
  EXPECT_EQ(o.service.store_poses_every, 3);
  EXPECT_EQ(o.service.incremental.local_hops, 2);
  EXPECT_EQ(o.service.incremental.local_max_vertices, 16u);
  EXPECT_EQ(o.service.incremental.local_max_iterations, 4);
  EXPECT_EQ(o.service.incremental.solver.num_threads, 2);
  EXPECT_EQ(o.service.incremental.solver.function_tolerance, 1e-9);
}

TEST(BackendNodeConfigFile, ErrorsNameTheFileAndTheKey) {
  const test::TempDir dir;
  auto error_of = [&](const std::string& text) {
    const auto file = Write(dir.path(), "node.json", text);
    try {
      ReadBackendNodeOptions(file);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string file = (dir.path() / "node.json").string();
  EXPECT_EQ(error_of(R"({"backend": {"store": 3}})"), file + ": backend.store: must be a string");
  EXPECT_EQ(error_of(R"({"domain": 300})"), file + ": domain: must be in [0, 232]");
  EXPECT_EQ(error_of(R"({"domain": -1})"), file + ": domain: must be in [0, 232]");
  EXPECT_EQ(error_of(R"({"backend": {"max_batch": 1.5}})"),
            file + ": backend.max_batch: must be an integer");
  EXPECT_THAT(error_of(R"({"backend": {"stor": "x"}})"),
              HasSubstr(file + ": backend.stor: unknown key"));
  EXPECT_THAT(error_of(R"({"backnd": {}})"), HasSubstr(file + ": backnd: unknown key"));
  EXPECT_EQ(error_of(R"({"backend": []})"), file + ": backend: must be a JSON object");
  EXPECT_THAT(error_of(R"({"backend": {"synchronous": "sometimes"}})"),
              HasSubstr(file + ": backend.synchronous: must be"));
  EXPECT_THAT(error_of("{"), HasSubstr(file + ": not valid JSON"));
  EXPECT_THAT(error_of("[1]"), HasSubstr(file + ": must be a JSON object"));
}

TEST(BackendNodeCommand, ABadConfigurationIsReportedAndTheExitCodeIsNonZero) {
  const test::TempDir dir;
  const auto file = Write(dir.path(), "bad.json", R"({"backend": {"store": false}})");
  const cairn::test::RunResult r =
      cairn::test::RunCairn("node backend --config " + file.string(), dir.path());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr(file.string() + ": backend.store: must be a string"));
}

}  // namespace
}  // namespace cairn::nodes

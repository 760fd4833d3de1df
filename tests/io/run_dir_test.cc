#include "counterswarm/io/run_dir.h"

#include <gtest/gtest.h>

#include "counterswarm/io/atomic_file.h"
#include "support/temp_dir.h"

namespace counterswarm::io {
namespace {

TEST(RunDir, WritesConfigAndMeta) {
  testing::TempDir dir;
  RunDir run(dir.path() / "run", "seed = 1\n", "counterswarm fly --seed 1");
  // Only what is written: no empty checkpoints/ or replays/ (they come with their files).
  EXPECT_FALSE(std::filesystem::exists(run.checkpoints()));
  EXPECT_FALSE(std::filesystem::exists(run.replays()));
  EXPECT_EQ(ReadFile(run.root() / "config.toml"), "seed = 1\n");
  run.Finish({{"crashes", 0}});
  const auto meta = nlohmann::json::parse(ReadFile(run.root() / "meta.json"));
  EXPECT_EQ(meta["command_line"], "counterswarm fly --seed 1");
  EXPECT_EQ(meta["version"], COUNTERSWARM_VERSION);
  EXPECT_TRUE(meta.contains("end_time"));
  EXPECT_EQ(meta["summary"]["crashes"], 0);
}

}  // namespace
}  // namespace counterswarm::io

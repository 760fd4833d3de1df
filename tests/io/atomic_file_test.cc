#include "counterswarm/io/atomic_file.h"

#include <gtest/gtest.h>

#include "counterswarm/common/check.h"
#include "support/error_of.h"
#include "support/temp_dir.h"

namespace counterswarm::io {
namespace {

TEST(AtomicFile, WritesReplacesAndLeavesNoTemp) {
  testing::TempDir dir;
  const auto path = dir.path() / "sub" / "ckpt.bin";
  AtomicWriteFile(path, "first");
  AtomicWriteFile(path, "second");
  EXPECT_EQ(ReadFile(path), "second");
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(path.parent_path())) {
    (void)e;
    ++entries;
  }
  EXPECT_EQ(entries, 1);
}

TEST(AtomicFile, ErrorsNameThePath) {
  const std::string msg = testing::ErrorOf([] { ReadFile("/nonexistent/dir/x.json"); });
  EXPECT_NE(msg.find("/nonexistent/dir/x.json"), std::string::npos) << msg;
  EXPECT_THROW(AtomicWriteFile("/proc/cs_cannot/x", "a"), Error);
}

}  // namespace
}  // namespace counterswarm::io

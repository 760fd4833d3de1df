#include "counterswarm/io/atomic_file.h"

#include <gtest/gtest.h>

#include "counterswarm/common/check.h"
#include "test_dir.h"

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
  try {
    ReadFile("/nonexistent/dir/x.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/x.json"), std::string::npos);
  }
  EXPECT_THROW(AtomicWriteFile("/proc/cs_cannot/x", "a"), Error);
}

}  // namespace
}  // namespace counterswarm::io

#include "counterswarm/io/checkpoint.h"

#include <string>

#include <gtest/gtest.h>

#include "counterswarm/common/check.h"
#include "counterswarm/io/atomic_file.h"
#include "support/temp_dir.h"

namespace counterswarm::io {
namespace {

std::string ErrorOf(const std::string& bytes, std::string_view kind = "") {
  try {
    ParseCheckpoint(bytes, "ck.bin", kind);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

Checkpoint Sample() {
  Checkpoint c;
  c.kind = "ppo";
  c.Set("trainer", "{\"env_steps\": 8192}");
  c.Set("model", std::string("\0\1\2binary\n payload", 18));
  return c;
}

TEST(Checkpoint, RoundTripKeepsEverySectionByteForByte) {
  testing::TempDir dir;
  const auto path = dir.path() / "sub" / "latest.ckpt";
  WriteCheckpoint(path, Sample());
  const Checkpoint back = ReadCheckpoint(path, "ppo");
  EXPECT_EQ(back.kind, "ppo");
  ASSERT_EQ(back.sections.size(), 2u);
  EXPECT_EQ(back.Get("trainer", "x"), "{\"env_steps\": 8192}");
  EXPECT_EQ(back.Get("model", "x"), std::string("\0\1\2binary\n payload", 18));
  EXPECT_EQ(back.Find("optimizer"), nullptr);
  EXPECT_THROW(back.Get("optimizer", "x"), Error);
}

TEST(Checkpoint, TruncatedCorruptForeignAndWrongKindAreClearErrors) {
  const std::string good = SerializeCheckpoint(Sample());
  EXPECT_EQ(ErrorOf(good), "");
  EXPECT_NE(ErrorOf(good.substr(0, good.size() - 3)).find("truncated or padded checkpoint"),
            std::string::npos);
  EXPECT_NE(ErrorOf(good.substr(0, 40)).find("truncated checkpoint (header has no end line)"),
            std::string::npos);
  std::string flipped = good;
  flipped.back() ^= 1;
  EXPECT_NE(ErrorOf(flipped).find("section 'model' fails its checksum"), std::string::npos)
      << ErrorOf(flipped);
  EXPECT_NE(ErrorOf("hello world").find("is not a counterswarm checkpoint"), std::string::npos);
  EXPECT_NE(ErrorOf(good, "sac").find("is a 'ppo' checkpoint, expected 'sac'"), std::string::npos);
  std::string future = good;
  future.replace(future.find(" 1\n"), 3, " 9\n");
  EXPECT_NE(ErrorOf(future).find("checkpoint format 9, this build reads format 1"),
            std::string::npos);
}

TEST(Checkpoint, BareTorchArchivesAreReadAsOneLegacySection) {
  const std::string zip = std::string("PK\x03\x04", 4) + "rest of a zip";
  const Checkpoint c = ParseCheckpoint(zip, "old.pt", "ppo");
  EXPECT_EQ(c.kind, "ppo");
  EXPECT_EQ(c.Get("legacy", "old.pt"), zip);
}

TEST(Checkpoint, MissingFileNamesThePath) {
  testing::TempDir dir;
  try {
    ReadCheckpoint(dir.path() / "nope.ckpt");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("nope.ckpt"), std::string::npos);
  }
}

TEST(Checkpoint, Fnv1aMatchesTheReferenceVectors) {
  EXPECT_EQ(Fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(Fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(Fnv1a64("foobar"), 0x85944171f73967e8ull);
}

}  // namespace
}  // namespace counterswarm::io

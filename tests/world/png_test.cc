#include "counterswarm/world/png.h"

#include <vector>

#include <gtest/gtest.h>

#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

#include "counterswarm/common/check.h"
#include "support/temp_dir.h"

namespace counterswarm::world {
namespace {

TEST(Png, SixteenBitRoundTripIsExact) {
  counterswarm::testing::TempDir dir;
  const int w = 7, h = 5;
  std::vector<uint16_t> px(w * h);
  for (int i = 0; i < w * h; ++i) px[i] = static_cast<uint16_t>(i * 1999 + (i % 3) * 40000);
  const auto path = dir.path() / "a.png";
  WritePng16(path, w, h, px);
  int rw = 0, rh = 0, ch = 0;
  EXPECT_TRUE(stbi_is_16_bit(path.c_str()));
  stbi_us* back = stbi_load_16(path.c_str(), &rw, &rh, &ch, 0);
  ASSERT_NE(back, nullptr) << stbi_failure_reason();
  EXPECT_EQ(rw, w);
  EXPECT_EQ(rh, h);
  EXPECT_EQ(ch, 1);
  for (int i = 0; i < w * h; ++i) EXPECT_EQ(back[i], px[i]) << i;
  stbi_image_free(back);
}

TEST(Png, EightBitRoundTrip) {
  counterswarm::testing::TempDir dir;
  std::vector<uint8_t> px = {0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110};
  WritePng8(dir.path() / "b.png", 2, 2, 3, px);
  int w = 0, h = 0, ch = 0;
  stbi_uc* back = stbi_load((dir.path() / "b.png").c_str(), &w, &h, &ch, 0);
  ASSERT_NE(back, nullptr);
  EXPECT_EQ(ch, 3);
  for (int i = 0; i < 12; ++i) EXPECT_EQ(back[i], px[i]);
  stbi_image_free(back);
}

TEST(Png, BadArgumentsAreErrors) {
  counterswarm::testing::TempDir dir;
  std::vector<uint16_t> px(5);
  EXPECT_THROW(WritePng16(dir.path() / "c.png", 2, 2, px), Error);
  EXPECT_THROW(WritePng16(dir.path() / "no/such/dir/c.png", 5, 1, px), Error);
}

}  // namespace
}  // namespace counterswarm::world

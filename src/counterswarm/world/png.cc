#include "counterswarm/world/png.h"

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#include <stb/stb_image_write.h>

#include "counterswarm/common/check.h"

namespace counterswarm::world {
namespace {

uint32_t Crc32(const uint8_t* data, size_t n, uint32_t crc = 0) {
  crc = ~crc;
  for (size_t i = 0; i < n; ++i) {
    crc ^= data[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

void PutU32(std::vector<uint8_t>* out, uint32_t v) {
  out->push_back(static_cast<uint8_t>(v >> 24));
  out->push_back(static_cast<uint8_t>(v >> 16));
  out->push_back(static_cast<uint8_t>(v >> 8));
  out->push_back(static_cast<uint8_t>(v));
}

// Appends one chunk: length, type, data, CRC over type + data.
void PutChunk(std::vector<uint8_t>* out, const char type[4], const uint8_t* data, size_t n) {
  PutU32(out, static_cast<uint32_t>(n));
  const size_t start = out->size();
  out->insert(out->end(), type, type + 4);
  out->insert(out->end(), data, data + n);
  PutU32(out, Crc32(out->data() + start, n + 4));
}

void WriteBytes(const std::filesystem::path& path, const std::vector<uint8_t>& bytes) {
  FILE* f = std::fopen(path.c_str(), "wb");
  ThrowUnless(f != nullptr, "cannot open '{}' for writing", path.string());
  const size_t written = std::fwrite(bytes.data(), 1, bytes.size(), f);
  const bool ok = std::fclose(f) == 0 && written == bytes.size();
  ThrowUnless(ok, "failed writing '{}'", path.string());
}

}  // namespace

void WritePng16(const std::filesystem::path& path, int width, int height,
                std::span<const uint16_t> pixels) {
  ThrowUnless(width > 0 && height > 0 && pixels.size() == static_cast<size_t>(width) * height,
              "WritePng16: {} pixels do not make a {}x{} image", pixels.size(), width, height);
  // Raw scanlines: filter byte 0 (none), then big-endian samples.
  std::vector<uint8_t> raw;
  raw.reserve(static_cast<size_t>(height) * (1 + 2 * width));
  for (int r = 0; r < height; ++r) {
    raw.push_back(0);
    for (int c = 0; c < width; ++c) {
      const uint16_t v = pixels[static_cast<size_t>(r) * width + c];
      raw.push_back(static_cast<uint8_t>(v >> 8));
      raw.push_back(static_cast<uint8_t>(v & 0xFF));
    }
  }
  int zlen = 0;
  unsigned char* z = stbi_zlib_compress(raw.data(), static_cast<int>(raw.size()), &zlen, 8);
  ThrowUnless(z != nullptr, "WritePng16: compression failed for '{}'", path.string());

  std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<uint8_t> ihdr;
  PutU32(&ihdr, static_cast<uint32_t>(width));
  PutU32(&ihdr, static_cast<uint32_t>(height));
  ihdr.insert(ihdr.end(), {16, 0, 0, 0, 0});  // bit depth 16, gray, deflate, filter 0, no interlace
  PutChunk(&png, "IHDR", ihdr.data(), ihdr.size());
  PutChunk(&png, "IDAT", z, static_cast<size_t>(zlen));
  STBIW_FREE(z);
  PutChunk(&png, "IEND", nullptr, 0);
  WriteBytes(path, png);
}

void WritePng8(const std::filesystem::path& path, int width, int height, int channels,
               std::span<const uint8_t> pixels) {
  ThrowUnless(channels >= 1 && channels <= 4, "WritePng8: channels must be 1..4, got {}",
              channels);
  ThrowUnless(width > 0 && height > 0 &&
                  pixels.size() == static_cast<size_t>(width) * height * channels,
              "WritePng8: {} bytes do not make a {}x{}x{} image", pixels.size(), width, height,
              channels);
  const int ok = stbi_write_png(path.c_str(), width, height, channels, pixels.data(),
                                width * channels);
  ThrowUnless(ok != 0, "cannot write PNG '{}'", path.string());
}

}  // namespace counterswarm::world

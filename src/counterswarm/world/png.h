// PNG output for camera images. stb_image_write only writes 8-bit channels, so 16-bit
// grayscale PNGs (depth in millimetres, exact segmentation ids) are assembled here from
// stb's zlib compressor: signature, IHDR (bit depth 16, colour type 0), one IDAT, IEND.
// 8-bit grayscale/RGB images go straight through stbi_write_png.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>

namespace counterswarm::world {

/// Writes a 16-bit grayscale PNG (row-major, top row first). Throws Error on I/O failure
/// or when `pixels.size() != width * height`.
void WritePng16(const std::filesystem::path& path, int width, int height,
                std::span<const uint16_t> pixels);

/// Writes an 8-bit PNG with `channels` (1 gray, 3 RGB, 4 RGBA) interleaved per pixel.
void WritePng8(const std::filesystem::path& path, int width, int height, int channels,
               std::span<const uint8_t> pixels);

}  // namespace counterswarm::world

#pragma once
// An 8-bit RGB picture and its PNG encoding (libpng).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace caging::reports {

/// Row-major RGB pixels, top row first, 3 bytes per pixel.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3, 0) {}
  [[nodiscard]] std::array<std::uint8_t, 3> pixel(int x, int y) const;
  /// Number of distinct colours (a blank picture has one).
  [[nodiscard]] int distinct_colours() const;
};

/// PNG file bytes of the image. Throws std::runtime_error when libpng fails.
[[nodiscard]] std::string encode_png(const Image& image);
/// Decodes PNG bytes (any colour type) to RGB. Throws std::runtime_error on a bad PNG.
[[nodiscard]] Image decode_png(const std::string& bytes);
/// Encodes and writes atomically (temp name + rename).
void write_png(const std::string& path, const Image& image);

}  // namespace caging::reports

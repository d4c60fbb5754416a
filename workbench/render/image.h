// An RGBA frame in memory and its PNG form (docs/design.md "Rendering", "Snapshots"): what the
// off-screen renderer hands back, what snapshot tests compare and what files hold. PNGs are
// written by libpng with fixed settings (no time stamp, no gamma chunk), so the same pixels
// always give the same bytes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace beams::render {

// 8-bit RGBA pixels, row-major, top row first.
struct RgbaImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgba;  // width * height * 4 bytes

  bool empty() const { return width <= 0 || height <= 0; }
  const uint8_t* at(int x, int y) const { return rgba.data() + (static_cast<size_t>(y) * width + x) * 4; }
  uint8_t* at(int x, int y) { return rgba.data() + (static_cast<size_t>(y) * width + x) * 4; }
};

// every pixel's alpha set to 255 (the colours are already composited over the background).
void MakeOpaque(RgbaImage* image);

// the PNG bytes of an image (8-bit RGBA, default compression).
std::string EncodePng(const RgbaImage& image);

// decode PNG bytes (any colour type libpng can expand to 8-bit RGBA); false and *why on
// failure.
bool DecodePng(const std::string& bytes, RgbaImage* image, std::string* why);

// read a PNG file; false and *why ("FILE: ...") on failure.
bool ReadPng(const std::string& path, RgbaImage* image, std::string* why);

// write bytes to "<path>.tmp-<pid>", then rename over path: no partial file is ever left.
// False and *why on failure.
bool WriteBytesAtomically(const std::string& path, const std::string& bytes, std::string* why);

// EncodePng + WriteBytesAtomically.
bool WritePng(const std::string& path, const RgbaImage& image, std::string* why);

}  // namespace beams::render

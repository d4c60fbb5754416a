#include "workbench/render/image.h"

#include <png.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace beams::render {

namespace {

void AppendBytes(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), length);
}

void NoFlush(png_structp) {}

struct ReadCursor {
  const std::string* bytes = nullptr;
  size_t at = 0;
};

void ReadBytes(png_structp png, png_bytep data, png_size_t length) {
  auto* cur = static_cast<ReadCursor*>(png_get_io_ptr(png));
  if (cur->at + length > cur->bytes->size()) png_error(png, "truncated PNG data");
  std::memcpy(data, cur->bytes->data() + cur->at, length);
  cur->at += length;
}

void PngError(png_structp png, png_const_charp message) {
  auto* why = static_cast<std::string*>(png_get_error_ptr(png));
  if (why) *why = message;
  png_longjmp(png, 1);
}

void PngWarning(png_structp, png_const_charp) {}

}  // namespace

void MakeOpaque(RgbaImage* image) {
  for (size_t k = 3; k < image->rgba.size(); k += 4) image->rgba[k] = 255;
}

std::string EncodePng(const RgbaImage& image) {
  std::string out;
  std::string error;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, PngError, PngWarning);
  png_infop info = png_create_info_struct(png);
  std::vector<png_bytep> rows(static_cast<size_t>(image.height));
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return {};
  }
  png_set_write_fn(png, &out, AppendBytes, NoFlush);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
               PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y)
    rows[static_cast<size_t>(y)] = const_cast<png_bytep>(image.rgba.data() + static_cast<size_t>(y) * image.width * 4);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

namespace {

// what a decode builds, owned by the caller's frame: the function that calls setjmp keeps
// only pointers set before it, so a longjmp out of libpng leaves no C++ object half-changed
// (C11 7.13.2.1; GCC's -Wclobbered).
struct PngDecode {
  ReadCursor cursor;
  std::string error;
  RgbaImage out;
  std::vector<png_bytep> rows;
};

bool DecodeInto(PngDecode* d) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &d->error, PngError, PngWarning);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_set_read_fn(png, &d->cursor, ReadBytes);
  png_read_info(png, info);
  // expand everything to 8-bit RGBA.
  const png_byte colour = png_get_color_type(png, info);
  if (png_get_bit_depth(png, info) == 16) png_set_strip_16(png);
  if (colour == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (colour == PNG_COLOR_TYPE_GRAY || colour == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(png);
  if (png_get_bit_depth(png, info) < 8) png_set_expand(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  if (!(colour & PNG_COLOR_MASK_ALPHA) && !png_get_valid(png, info, PNG_INFO_tRNS))
    png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
  png_read_update_info(png, info);
  d->out.width = static_cast<int>(png_get_image_width(png, info));
  d->out.height = static_cast<int>(png_get_image_height(png, info));
  if (png_get_rowbytes(png, info) != static_cast<size_t>(d->out.width) * 4) png_error(png, "unsupported pixel layout");
  d->out.rgba.resize(static_cast<size_t>(d->out.width) * d->out.height * 4);
  d->rows.resize(static_cast<size_t>(d->out.height));
  for (int y = 0; y < d->out.height; ++y)
    d->rows[static_cast<size_t>(y)] = d->out.rgba.data() + static_cast<size_t>(y) * d->out.width * 4;
  png_read_image(png, d->rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

}  // namespace

bool DecodePng(const std::string& bytes, RgbaImage* image, std::string* why) {
  if (bytes.size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) != 0) {
    if (why) *why = "not a PNG file";
    return false;
  }
  PngDecode d;
  d.cursor.bytes = &bytes;
  if (!DecodeInto(&d)) {
    if (why) *why = "bad PNG data: " + d.error;
    return false;
  }
  *image = std::move(d.out);
  return true;
}

bool ReadPng(const std::string& path, RgbaImage* image, std::string* why) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (why) *why = path + ": cannot read the file";
    return false;
  }
  std::ostringstream bytes;
  bytes << in.rdbuf();
  std::string inner;
  if (!DecodePng(bytes.str(), image, &inner)) {
    if (why) *why = path + ": expected a PNG image, found " + inner;
    return false;
  }
  return true;
}

bool WriteBytesAtomically(const std::string& path, const std::string& bytes, std::string* why) {
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) {
    if (why) *why = path + ": cannot write here (" + std::strerror(errno) + ")";
    return false;
  }
  const bool wrote = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  const bool closed = std::fclose(f) == 0;
  if (!wrote || !closed) {
    std::remove(tmp.c_str());
    if (why) *why = path + ": write failed (disk full or device error); nothing was written";
    return false;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    if (why) *why = path + ": cannot rename the temporary file into place (" + std::strerror(errno) + ")";
    std::remove(tmp.c_str());
    return false;
  }
  return true;
}

bool WritePng(const std::string& path, const RgbaImage& image, std::string* why) {
  if (image.empty()) {
    if (why) *why = path + ": nothing to write (empty image)";
    return false;
  }
  return WriteBytesAtomically(path, EncodePng(image), why);
}

}  // namespace beams::render

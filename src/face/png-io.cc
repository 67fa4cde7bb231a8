// face/png-io.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "face/png-io.h"

#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "base/log.h"

namespace lipkit {

namespace {

struct FileCloser {
  void operator()(FILE *f) const {
    if (f) fclose(f);
  }
};
typedef std::unique_ptr<FILE, FileCloser> FilePtr;

// libpng reports errors through longjmp; the message is kept here so that
// it can be thrown as a C++ exception after the jump, outside libpng.
struct PngErrorState {
  char message[256] = "";
};

void PngError(png_structp png, png_const_charp msg) {
  auto *st = static_cast<PngErrorState *>(png_get_error_ptr(png));
  std::snprintf(st->message, sizeof(st->message), "%s", msg);
  png_longjmp(png, 1);
}
void PngWarning(png_structp, png_const_charp) {}

void WritePngGeneric(const std::string &filename, int32 width, int32 height,
                     int color_type, int bit_depth, const uint8 *rows,
                     std::size_t row_bytes, bool swap16) {
  FilePtr fp(fopen(filename.c_str(), "wb"));
  if (!fp)
    LK_ERR << "could not open " << filename
           << " for writing: " << std::strerror(errno);
  PngErrorState err;
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, &err, PngError, PngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    LK_ERR << "libpng could not allocate a writer for " << filename;
  }
  std::vector<png_bytep> ptrs(height);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    LK_ERR << "writing PNG " << filename << ": " << err.message;
  }
  png_init_io(png, fp.get());
  // Depth maps are written often and read often; a fast zlib level keeps
  // both cheap at a small cost in size.
  png_set_compression_level(png, 1);
  png_set_IHDR(png, info, width, height, bit_depth, color_type,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (swap16) png_set_swap(png);  // PNG is big-endian; our samples are native
  for (int32 y = 0; y < height; ++y)
    ptrs[y] = const_cast<png_bytep>(rows + y * row_bytes);
  png_write_image(png, ptrs.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (fflush(fp.get()) != 0 || ferror(fp.get()))
    LK_ERR << "error writing " << filename << ": " << std::strerror(errno);
}

bool LittleEndian() {
  uint16 x = 1;
  uint8 b;
  std::memcpy(&b, &x, 1);
  return b == 1;
}

// Reads into 8- or 16-bit samples with `want_channels` channels.
template <typename T>
void ReadPngGeneric(const std::string &filename, bool want_rgb, Image<T> *img) {
  FilePtr fp(fopen(filename.c_str(), "rb"));
  if (!fp)
    LK_ERR << "could not open PNG " << filename << ": " << std::strerror(errno);
  uint8 sig[8];
  if (fread(sig, 1, 8, fp.get()) != 8 || png_sig_cmp(sig, 0, 8) != 0)
    LK_ERR << filename << " is not a PNG file";
  PngErrorState err;
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, &err, PngError, PngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    LK_ERR << "libpng could not allocate a reader for " << filename;
  }
  std::vector<png_bytep> ptrs;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    LK_ERR << "reading PNG " << filename << ": " << err.message;
  }
  png_init_io(png, fp.get());
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  int32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
  int color = png_get_color_type(png, info);
  int depth = png_get_bit_depth(png, info);
  std::string problem;
  if (want_rgb) {
    if (depth == 16) png_set_strip_16(png);
    if (color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
    if (color == PNG_COLOR_TYPE_GRAY || color == PNG_COLOR_TYPE_GRAY_ALPHA) {
      if (depth < 8) png_set_expand_gray_1_2_4_to_8(png);
      png_set_gray_to_rgb(png);
    }
    if (color & PNG_COLOR_MASK_ALPHA) png_set_strip_alpha(png);
  } else {
    if (color != PNG_COLOR_TYPE_GRAY) {
      problem = "expected a single-channel (greyscale) depth PNG";
    } else if (depth < 8) {
      problem = "expected an 8- or 16-bit greyscale PNG";
    } else if (depth == 16 && LittleEndian()) {
      png_set_swap(png);
    }
  }
  if (!problem.empty()) {
    png_destroy_read_struct(&png, &info, nullptr);
    LK_ERR << "reading PNG " << filename << ": " << problem;
  }
  png_read_update_info(png, info);
  std::size_t row_bytes = png_get_rowbytes(png, info);
  std::vector<uint8> buf(row_bytes * h);
  ptrs.resize(h);
  for (int32 y = 0; y < h; ++y) ptrs[y] = buf.data() + y * row_bytes;
  png_read_image(png, ptrs.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  int32 ch = want_rgb ? 3 : 1;
  img->Resize(w, h, ch);
  if (!want_rgb && depth == 8) {
    for (std::size_t i = 0; i < img->data.size(); ++i) img->data[i] = buf[i];
  } else {
    std::memcpy(img->data.data(), buf.data(), img->data.size() * sizeof(T));
  }
}

}  // namespace

void WritePng16(const std::string &filename, const DepthImage &img) {
  LK_ASSERT(img.channels == 1);
  WritePngGeneric(filename, img.width, img.height, PNG_COLOR_TYPE_GRAY, 16,
                  reinterpret_cast<const uint8 *>(img.data.data()),
                  static_cast<std::size_t>(img.width) * 2, LittleEndian());
}

void ReadPng16(const std::string &filename, DepthImage *img) {
  ReadPngGeneric(filename, false, img);
}

void WritePngRgb(const std::string &filename, const RgbImage &img) {
  LK_ASSERT(img.channels == 3);
  WritePngGeneric(filename, img.width, img.height, PNG_COLOR_TYPE_RGB, 8,
                  img.data.data(), static_cast<std::size_t>(img.width) * 3,
                  false);
}

void ReadPngRgb(const std::string &filename, RgbImage *img) {
  ReadPngGeneric(filename, true, img);
}

}  // namespace lipkit

// face/png-io.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "face/png-io.h"

#include <png.h>

#include <algorithm>
#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "base/log.h"
#include "base/read-limits.h"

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

// What one PNG read holds: libpng's structures and the row buffers, all
// plain C memory owned here.  libpng reports errors by longjmp back into
// the function that called setjmp, skipping destructors of every C++ object
// constructed since; so the two functions that call setjmp below have no
// such objects, keep nothing in locals that they use after the jump, and
// leave the cleaning up to this struct's destructor in their caller.
struct PngReader {
  PngErrorState err;
  png_structp png = nullptr;
  png_infop info = nullptr;
  uint8 *buf = nullptr;      // height * row_bytes (malloc)
  png_bytep *rows = nullptr;  // height pointers into buf (malloc)
  int32 width = 0, height = 0;
  int color = 0, depth = 0;
  const char *problem = nullptr;  // a format lipkit does not read
  ~PngReader() {
    if (png) png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
    std::free(rows);
    std::free(buf);
  }
};

// Reads the header and sets the transformations.  False on a libpng error
// (its message is in r->err).
bool ReadPngHeader(FILE *fp, bool want_rgb, PngReader *r) {
  if (setjmp(png_jmpbuf(r->png))) return false;
  png_init_io(r->png, fp);
  png_set_sig_bytes(r->png, 8);
  png_read_info(r->png, r->info);
  r->width = png_get_image_width(r->png, r->info);
  r->height = png_get_image_height(r->png, r->info);
  r->color = png_get_color_type(r->png, r->info);
  r->depth = png_get_bit_depth(r->png, r->info);
  if (want_rgb) {
    if (r->depth == 16) png_set_strip_16(r->png);
    if (r->color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(r->png);
    if (r->color == PNG_COLOR_TYPE_GRAY ||
        r->color == PNG_COLOR_TYPE_GRAY_ALPHA) {
      if (r->depth < 8) png_set_expand_gray_1_2_4_to_8(r->png);
      png_set_gray_to_rgb(r->png);
    }
    if (r->color & PNG_COLOR_MASK_ALPHA) png_set_strip_alpha(r->png);
  } else {
    if (r->color != PNG_COLOR_TYPE_GRAY) {
      r->problem = "expected a single-channel (greyscale) depth PNG";
    } else if (r->depth < 8) {
      r->problem = "expected an 8- or 16-bit greyscale PNG";
    } else if (r->depth == 16 && LittleEndian()) {
      png_set_swap(r->png);
    }
  }
  return true;
}

// Allocates the rows (malloc, owned by *r) and reads the image.  False on
// a libpng error (a truncated or corrupt file) or when out of memory.
bool ReadPngRows(PngReader *r) {
  if (setjmp(png_jmpbuf(r->png))) return false;
  png_read_update_info(r->png, r->info);
  const std::size_t row_bytes = png_get_rowbytes(r->png, r->info);
  r->buf = static_cast<uint8 *>(
      std::malloc(std::max<std::size_t>(1, row_bytes * r->height)));
  r->rows = static_cast<png_bytep *>(
      std::malloc(std::max<std::size_t>(1, sizeof(png_bytep) * r->height)));
  if (r->buf == nullptr || r->rows == nullptr) {
    std::snprintf(r->err.message, sizeof(r->err.message), "out of memory");
    return false;
  }
  for (int32 y = 0; y < r->height; ++y) r->rows[y] = r->buf + y * row_bytes;
  png_read_image(r->png, r->rows);
  png_read_end(r->png, nullptr);
  return true;
}

// Reads into 8-bit RGB or 8/16-bit greyscale samples.
template <typename T>
void ReadPngGeneric(const std::string &filename, bool want_rgb, Image<T> *img) {
  FilePtr fp(fopen(filename.c_str(), "rb"));
  if (!fp)
    LK_ERR << "could not open PNG " << filename << ": " << std::strerror(errno);
  uint8 sig[8];
  if (fread(sig, 1, 8, fp.get()) != 8 || png_sig_cmp(sig, 0, 8) != 0)
    LK_ERR << filename << " is not a PNG file";
  PngReader r;
  r.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &r.err, PngError,
                                 PngWarning);
  r.info = r.png ? png_create_info_struct(r.png) : nullptr;
  if (!r.info) LK_ERR << "libpng could not allocate a reader for " << filename;
  if (!ReadPngHeader(fp.get(), want_rgb, &r))
    LK_ERR << "reading PNG " << filename << ": " << r.err.message;
  if (r.problem) LK_ERR << "reading PNG " << filename << ": " << r.problem;
  const int32 ch = want_rgb ? 3 : 1;
  // The shared limit of base/read-limits.h, before anything is allocated.
  CheckReadSize("PNG " + filename + " (width x height x channels)", r.width,
                r.height, ch);
  if (!ReadPngRows(&r))
    LK_ERR << "reading PNG " << filename << ": " << r.err.message;
  img->Resize(r.width, r.height, ch);
  if (!want_rgb && r.depth == 8) {
    for (std::size_t i = 0; i < img->data.size(); ++i) img->data[i] = r.buf[i];
  } else {
    std::memcpy(img->data.data(), r.buf, img->data.size() * sizeof(T));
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

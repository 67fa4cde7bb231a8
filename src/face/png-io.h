// face/png-io.h -- PNG images through libpng: 16-bit grey (depth maps) and
// 8-bit RGB (colour frames).
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_FACE_PNG_IO_H_
#define LIPKIT_FACE_PNG_IO_H_

#include <string>
#include <vector>

#include "base/types.h"

namespace lipkit {

/// A row-major image with `channels` interleaved samples per pixel.
template <typename T>
struct Image {
  int32 width = 0, height = 0, channels = 1;
  std::vector<T> data;
  void Resize(int32 w, int32 h, int32 c) {
    width = w;
    height = h;
    channels = c;
    data.assign(static_cast<std::size_t>(w) * h * c, T(0));
  }
  T &At(int32 x, int32 y, int32 c = 0) {
    return data[(static_cast<std::size_t>(y) * width + x) * channels + c];
  }
  const T &At(int32 x, int32 y, int32 c = 0) const {
    return data[(static_cast<std::size_t>(y) * width + x) * channels + c];
  }
};

typedef Image<uint16> DepthImage;  ///< depth-PNG units, 0 = no measurement
typedef Image<uint8> RgbImage;     ///< 3 channels

/// Writes a 16-bit greyscale PNG.  Throws naming the file on failure.
void WritePng16(const std::string &filename, const DepthImage &img);
/// Reads a greyscale PNG (8 or 16 bits; 8-bit values are widened as they
/// are, not rescaled).  Throws naming the file when it cannot, or when the
/// image is not single-channel.
void ReadPng16(const std::string &filename, DepthImage *img);
/// Writes an 8-bit RGB PNG.
void WritePngRgb(const std::string &filename, const RgbImage &img);
/// Reads any 8-bit PNG as RGB (grey is expanded, alpha dropped).
void ReadPngRgb(const std::string &filename, RgbImage *img);

}  // namespace lipkit

#endif  // LIPKIT_FACE_PNG_IO_H_

// base/types.h -- fixed-width integer and float types used across lipkit.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_BASE_TYPES_H_
#define LIPKIT_BASE_TYPES_H_

#include <cstdint>

namespace lipkit {

typedef std::int8_t int8;
typedef std::int16_t int16;
typedef std::int32_t int32;
typedef std::int64_t int64;
typedef std::uint8_t uint8;
typedef std::uint16_t uint16;
typedef std::uint32_t uint32;
typedef std::uint64_t uint64;

/// Default floating type of features and models (Kaldi's BaseFloat = float).
typedef float BaseFloat;

}  // namespace lipkit

#endif  // LIPKIT_BASE_TYPES_H_

// util/options-itf.h -- the interface option structs register themselves on.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_UTIL_OPTIONS_ITF_H_
#define LIPKIT_UTIL_OPTIONS_ITF_H_

#include <string>

#include "base/types.h"

namespace lipkit {

/// Options structs implement `void Register(OptionsItf *opts)` against this.
class OptionsItf {
 public:
  virtual ~OptionsItf() {}
  virtual void Register(const std::string &name, bool *ptr,
                        const std::string &doc) = 0;
  virtual void Register(const std::string &name, int32 *ptr,
                        const std::string &doc) = 0;
  virtual void Register(const std::string &name, uint32 *ptr,
                        const std::string &doc) = 0;
  virtual void Register(const std::string &name, float *ptr,
                        const std::string &doc) = 0;
  virtual void Register(const std::string &name, double *ptr,
                        const std::string &doc) = 0;
  virtual void Register(const std::string &name, std::string *ptr,
                        const std::string &doc) = 0;
};

}  // namespace lipkit

#endif  // LIPKIT_UTIL_OPTIONS_ITF_H_

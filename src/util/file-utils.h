// util/file-utils.h -- the few file-system queries the programs need:
// whether a path exists or is a directory, and making directories.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_UTIL_FILE_UTILS_H_
#define LIPKIT_UTIL_FILE_UTILS_H_

#include <string>

namespace lipkit {

/// True if `path` names anything stat() can see (file, directory, device).
bool FileExists(const std::string &path);

/// True if `path` is a directory (following symbolic links).
bool IsDirectory(const std::string &path);

/// Appends `line` and a newline to the file at `path` (created if absent),
/// e.g. one epoch's row of a training curve.  Throws if it cannot.
void AppendLine(const std::string &path, const std::string &line);

/// Creates `dir` and any missing parents (as mkdir -p); an existing
/// directory is fine.  Throws naming the first component it could not make.
void MakeDirectories(const std::string &dir);

}  // namespace lipkit

#endif  // LIPKIT_UTIL_FILE_UTILS_H_

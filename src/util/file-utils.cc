// util/file-utils.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "util/file-utils.h"

#include <fstream>

#include <sys/stat.h>

#include <cerrno>
#include <cstring>

#include "base/log.h"

namespace lipkit {

bool FileExists(const std::string &path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0;
}

bool IsDirectory(const std::string &path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

void MakeDirectories(const std::string &dir) {
  for (std::size_t pos = 1; pos <= dir.size(); ++pos) {
    if (pos != dir.size() && dir[pos] != '/') continue;
    const std::string sub = dir.substr(0, pos);
    if (mkdir(sub.c_str(), 0777) != 0 && errno != EEXIST)
      LK_ERR << "could not create directory " << sub << ": " << std::strerror(errno);
  }
  if (!dir.empty() && !IsDirectory(dir))
    LK_ERR << "could not create directory " << dir << ": a file of that name exists";
}

void AppendLine(const std::string &path, const std::string &line) {
  std::ofstream os(path, std::ios::app);
  os << line << '\n';
  os.close();
  if (!os) LK_ERR << "Cannot append to " << path;
}

}  // namespace lipkit

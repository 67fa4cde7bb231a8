// matrix/archive-test-utils.h -- for the matrix tests only: whole-file
// reads and archive parsing/writing without the table machinery, so the
// encodings can be checked byte for byte against Kaldi's own files.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_MATRIX_ARCHIVE_TEST_UTILS_H_
#define LIPKIT_MATRIX_ARCHIVE_TEST_UTILS_H_

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "base/log.h"

namespace lipkit {
namespace test_utils {

inline std::string ReadFile(const std::string &path) {
  std::ifstream is(path, std::ios::binary);
  EXPECT_TRUE(is.good()) << "cannot open " << path;
  std::ostringstream ss;
  ss << is.rdbuf();
  return ss.str();
}

// "key " then the holder's Read(), entry after entry.
template <class Holder>
std::vector<std::pair<std::string, typename Holder::T>> ParseArchive(
    const std::string &bytes) {
  std::istringstream is(bytes);
  std::vector<std::pair<std::string, typename Holder::T>> out;
  while (true) {
    // Skip the newlines between text-mode entries.
    while (is.peek() == '\n') is.get();
    if (is.peek() == EOF) break;
    std::string key;
    int c;
    while ((c = is.get()) != EOF && c != ' ') key.push_back(static_cast<char>(c));
    if (c == EOF) LK_ERR << "archive truncated in key '" << key << "'";
    Holder h;
    h.Read(is);
    out.emplace_back(key, h.Value());
  }
  return out;
}

template <class Holder>
std::string WriteArchive(
    const std::vector<std::pair<std::string, typename Holder::T>> &items,
    bool binary) {
  std::ostringstream os;
  for (const auto &kv : items) {
    os << kv.first << ' ';
    Holder::Write(os, binary, kv.second);
  }
  return os.str();
}

}  // namespace test_utils
}  // namespace lipkit

#endif  // LIPKIT_MATRIX_ARCHIVE_TEST_UTILS_H_

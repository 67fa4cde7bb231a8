// util/file-utils-test.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "util/file-utils.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "base/log.h"

namespace lipkit {
namespace {

TEST(FileUtils, MakeDirectoriesCreatesParentsAndAcceptsExisting) {
  char tmpl[] = "/tmp/file-utils-test-XXXXXX";
  ASSERT_NE(mkdtemp(tmpl), nullptr);
  const std::string root = tmpl, deep = root + "/a/b/c";
  EXPECT_FALSE(FileExists(deep));
  MakeDirectories(deep);
  EXPECT_TRUE(IsDirectory(deep));
  MakeDirectories(deep);  // again: nothing to do
  MakeDirectories(root + "/a/b/c/");  // a trailing slash too
  EXPECT_TRUE(IsDirectory(root + "/a"));
  std::ofstream(root + "/file") << "x";
  EXPECT_TRUE(FileExists(root + "/file"));
  EXPECT_FALSE(IsDirectory(root + "/file"));
  EXPECT_THROW(MakeDirectories(root + "/file"), Error);
  EXPECT_THROW(MakeDirectories(root + "/file/sub"), Error);
  EXPECT_EQ(std::system(("rm -rf " + root).c_str()), 0);
}

}  // namespace
}  // namespace lipkit

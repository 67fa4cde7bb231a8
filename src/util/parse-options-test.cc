// util/parse-options-test.cc
#include "util/parse-options.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "base/log.h"

namespace lipkit {
namespace {

struct Args {
  explicit Args(std::vector<std::string> a) : strs(std::move(a)) {
    for (auto &s : strs) ptrs.push_back(s.c_str());
  }
  int argc() const { return static_cast<int>(ptrs.size()); }
  const char *const *argv() const { return ptrs.data(); }
  std::vector<std::string> strs;
  std::vector<const char *> ptrs;
};

struct Opts {
  bool flag = false;
  int32 num = 3;
  uint32 unum = 4;
  float f = 0.5f;
  double d = 1.25;
  std::string s = "abc";
  void Register(OptionsItf *po) {
    po->Register("flag", &flag, "a flag");
    po->Register("num-bins", &num, "an int");
    po->Register("unum", &unum, "unsigned");
    po->Register("f", &f, "float");
    po->Register("d", &d, "double");
    po->Register("s", &s, "string");
  }
};

TEST(ParseOptions, ReadsTypedOptionsAndPositionals) {
  ParseOptions po("usage");
  Opts o;
  o.Register(&po);
  Args a({"prog", "--print-args=false", "--flag", "--num-bins=-7", "--unum=9",
          "--f=2.5", "--d=1e-3", "--s=hello world", "pos1", "pos2"});
  EXPECT_EQ(po.Read(a.argc(), a.argv()), 2);
  EXPECT_TRUE(o.flag);
  EXPECT_EQ(o.num, -7);
  EXPECT_EQ(o.unum, 9u);
  EXPECT_FLOAT_EQ(o.f, 2.5f);
  EXPECT_DOUBLE_EQ(o.d, 1e-3);
  EXPECT_EQ(o.s, "hello world");
  EXPECT_EQ(po.GetArg(1), "pos1");
  EXPECT_EQ(po.GetArg(2), "pos2");
  EXPECT_EQ(po.GetOptArg(3), "");
  EXPECT_THROW(po.GetArg(3), Error);
  EXPECT_STREQ(GetProgramName(), "prog");
}

TEST(ParseOptions, UnderscoresAreDashesAndBoolFalse) {
  ParseOptions po("usage");
  Opts o;
  o.flag = true;
  o.Register(&po);
  Args a({"prog", "--print-args=false", "--num_bins=5", "--flag=false"});
  po.Read(a.argc(), a.argv());
  EXPECT_EQ(o.num, 5);
  EXPECT_FALSE(o.flag);
}

TEST(ParseOptions, RejectsUnknownAndBadValues) {
  const std::vector<std::vector<std::string>> bad = {
      {"prog", "--nope=1"},   {"prog", "--num-bins=x"},
      {"prog", "--num-bins"}, {"prog", "--unum=-1"},
      {"prog", "--flag=yes"}, {"prog", "--f=1.5abc"},
      {"prog", "--num-bins=99999999999"}};
  for (const auto &b : bad) {
    ParseOptions po("usage");
    Opts o;
    o.Register(&po);
    Args a(b);
    EXPECT_THROW(po.Read(a.argc(), a.argv()), Error) << b[1];
  }
}

TEST(ParseOptions, UnknownOptionMessageNamesIt) {
  ParseOptions po("usage");
  Args a({"prog", "--frobnicate=3"});
  try {
    po.Read(a.argc(), a.argv());
    FAIL() << "no error";
  } catch (const Error &e) {
    EXPECT_NE(std::string(e.what()).find("--frobnicate"), std::string::npos);
  }
}

TEST(ParseOptions, ConfigFileIsOverriddenByCommandLine) {
  std::string cfg = testing::TempDir() + "/po-test.conf";
  {
    std::ofstream os(cfg);
    os << "# a comment\n--num-bins=40   # trailing comment\n\n--s=fromconfig\n";
  }
  ParseOptions po("usage");
  Opts o;
  o.Register(&po);
  Args a({"prog", "--print-args=false", "--s=cmdline", "--config=" + cfg});
  po.Read(a.argc(), a.argv());
  EXPECT_EQ(o.num, 40);
  EXPECT_EQ(o.s, "cmdline");
  std::remove(cfg.c_str());
}

TEST(ParseOptions, BadConfigLineAndMissingConfig) {
  std::string cfg = testing::TempDir() + "/po-test-bad.conf";
  {
    std::ofstream os(cfg);
    os << "num-bins=40\n";
  }
  {
    ParseOptions po("usage");
    Opts o;
    o.Register(&po);
    Args a({"prog", "--config=" + cfg});
    EXPECT_THROW(po.Read(a.argc(), a.argv()), Error);
  }
  {
    ParseOptions po("usage");
    Args a({"prog", "--config=/nonexistent/x.conf"});
    EXPECT_THROW(po.Read(a.argc(), a.argv()), Error);
  }
  std::remove(cfg.c_str());
}

TEST(ParseOptions, DoubleDashEndsOptions) {
  ParseOptions po("usage");
  Opts o;
  o.Register(&po);
  Args a({"prog", "--print-args=false", "--", "--num-bins=3"});
  EXPECT_EQ(po.Read(a.argc(), a.argv()), 1);
  EXPECT_EQ(po.GetArg(1), "--num-bins=3");
  EXPECT_EQ(o.num, 3);
}

TEST(ParseOptions, VerboseSetsLevelAndToStringListsValues) {
  ParseOptions po("usage");
  Opts o;
  o.Register(&po);
  Args a({"prog", "--print-args=false", "--verbose=2", "--num-bins=11"});
  po.Read(a.argc(), a.argv());
  EXPECT_EQ(GetVerboseLevel(), 2);
  SetVerboseLevel(0);
  std::string s = po.ToString();
  EXPECT_NE(s.find("--num-bins=11\n"), std::string::npos);
  EXPECT_NE(s.find("--s=abc\n"), std::string::npos);
}

TEST(Log, ErrorCarriesFormattedPrefixAndMessage) {
  SetProgramName("/usr/bin/some-prog");
  try {
    LK_ERR << "bad thing " << 42;
  } catch (const Error &e) {
    std::string w = e.what();
    EXPECT_EQ(w.rfind("ERROR (some-prog[", 0), 0u) << w;
    EXPECT_NE(w.find("parse-options-test.cc:"), std::string::npos) << w;
    EXPECT_EQ(e.message(), "bad thing 42");
    return;
  }
  FAIL();
}

TEST(Log, AssertThrows) {
  int x = 1;
  EXPECT_THROW(LK_ASSERT(x == 2), Error);
  EXPECT_NO_THROW(LK_ASSERT(x == 1));
}

}  // namespace
}  // namespace lipkit

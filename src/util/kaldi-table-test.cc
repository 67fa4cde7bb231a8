// util/kaldi-table-test.cc -- archives, scripts, pipes and error paths, on
// int32-vector and token tables (matrix tables are tested in src/matrix).
#include "util/kaldi-table.h"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "util/table-types.h"

namespace lipkit {
namespace {

typedef std::map<std::string, std::vector<int32>> VecMap;

VecMap SampleData() {
  return {{"a", {1, 2, 3}},
          {"b", {}},
          {"c", {-1, 2147483647, -2147483647 - 1}},
          {"d", {7}}};
}

std::string Tmp(const std::string &name) {
  return testing::TempDir() + "/lk-table-" + name;
}

std::string Slurp(const std::string &file) {
  std::ifstream is(file, std::ios::binary);
  std::stringstream ss;
  ss << is.rdbuf();
  return ss.str();
}

void WriteAll(const std::string &wspec, const VecMap &data) {
  Int32VectorWriter w(wspec);
  for (const auto &kv : data) w.Write(kv.first, kv.second);
  ASSERT_TRUE(w.Close());
}

VecMap ReadAll(const std::string &rspec) {
  VecMap out;
  SequentialInt32VectorReader r(rspec);
  for (; !r.Done(); r.Next()) out[r.Key()] = r.Value();
  EXPECT_TRUE(r.Close());
  return out;
}

TEST(Table, BinaryAndTextArchivesRoundTrip) {
  VecMap data = SampleData();
  WriteAll("ark:" + Tmp("b.ark"), data);
  WriteAll("ark,t:" + Tmp("t.ark"), data);
  EXPECT_EQ(ReadAll("ark:" + Tmp("b.ark")), data);
  EXPECT_EQ(ReadAll("ark:" + Tmp("t.ark")), data);
  EXPECT_EQ(Slurp(Tmp("t.ark")),
            "a 1 2 3 \nb \nc -1 2147483647 -2147483648 \nd 7 \n");
  // Binary: key, space, \0B, size byte, count, then size byte + value each.
  std::string b = Slurp(Tmp("b.ark"));
  EXPECT_EQ(b.substr(0, 4), std::string("a \0B", 4));
}

TEST(Table, ArkScpOffsetsAndScriptReading) {
  VecMap data = SampleData();
  WriteAll("ark,scp:" + Tmp("x.ark") + "," + Tmp("x.scp"), data);
  std::string scp = Slurp(Tmp("x.scp"));
  EXPECT_NE(scp.find("a " + Tmp("x.ark") + ":2\n"), std::string::npos) << scp;
  EXPECT_EQ(ReadAll("scp:" + Tmp("x.scp")), data);
  RandomAccessInt32VectorReader ra("scp:" + Tmp("x.scp"));
  EXPECT_TRUE(ra.HasKey("c"));
  EXPECT_FALSE(ra.HasKey("zz"));
  EXPECT_EQ(ra.Value("c"), data["c"]);
  EXPECT_EQ(ra.Value("a"), data["a"]);
  EXPECT_THROW(ra.Value("zz"), Error);
}

TEST(Table, RandomAccessArchiveUnsortedSortedAndCalledSorted) {
  VecMap data = SampleData();
  WriteAll("ark:" + Tmp("r.ark"), data);
  {
    RandomAccessInt32VectorReader ra("ark:" + Tmp("r.ark"));
    EXPECT_EQ(ra.Value("d"), data["d"]);
    EXPECT_EQ(ra.Value("a"), data["a"]);  // before d: kept in memory
    EXPECT_FALSE(ra.HasKey("q"));
    EXPECT_TRUE(ra.HasKey("b"));
  }
  {
    RandomAccessInt32VectorReader ra("ark,s:" + Tmp("r.ark"));
    EXPECT_FALSE(ra.HasKey("bb"));  // stops at c > bb
    EXPECT_TRUE(ra.HasKey("c"));
    EXPECT_TRUE(ra.HasKey("a"));
  }
  {
    RandomAccessInt32VectorReader ra("ark,s,cs:" + Tmp("r.ark"));
    EXPECT_TRUE(ra.HasKey("b"));
    EXPECT_EQ(ra.Value("c"), data["c"]);
    EXPECT_EQ(ra.Value("d"), data["d"]);
  }
}

TEST(Table, SortedArchiveOutOfOrderIsAnError) {
  {
    Int32VectorWriter w("ark,t:" + Tmp("unsorted.ark"));
    w.Write("b", {1});
    w.Write("a", {2});
    w.Write("c", {3});
  }
  RandomAccessInt32VectorReader ra("ark,s:" + Tmp("unsorted.ark"));
  EXPECT_THROW(ra.HasKey("c"), Error);
}

TEST(Table, PipesInBothDirections) {
  VecMap data = SampleData();
  std::string gz = Tmp("p.ark.gz");
  WriteAll("ark:| gzip -c > " + gz, data);
  EXPECT_EQ(ReadAll("ark:gunzip -c " + gz + " |"), data);
}

TEST(Table, GzipFilesAreReadAndWrittenDirectly) {
  VecMap data = SampleData();
  std::string gz = Tmp("direct.ark.gz");
  WriteAll("ark:" + gz, data);
  EXPECT_EQ(ReadAll("ark:" + gz), data);
  // It is a real gzip file: the gzip tool reads it.
  EXPECT_EQ(ReadAll("ark:gunzip -c " + gz + " |"), data);
  Int32VectorWriter w;
  EXPECT_FALSE(w.Open("ark,scp:" + gz + "," + Tmp("direct.scp")));
  {
    std::ofstream os(Tmp("gzoffset.scp"));
    os << "a " << gz << ":2\n";
  }
  EXPECT_THROW(ReadAll("scp:" + Tmp("gzoffset.scp")), Error);
}

TEST(WriteFileAtomic, WritesThroughDevicesAndKeepsGzip) {
  WriteFileAtomic("/dev/null", "discarded");
  struct stat st;
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode)) << "/dev/null was replaced";
  std::string gz = Tmp("atomic.txt.gz");
  WriteFileAtomic(gz, "hello\n");
  EXPECT_EQ(ReadWholeFile("gunzip -c " + gz + " |"), "hello\n");
  EXPECT_EQ(ReadWholeFile(gz), "hello\n");
}

TEST(Table, FailingOutputPipeMakesCloseFail) {
  Int32VectorWriter w("ark:| cat > /dev/null; exit 3");
  w.Write("a", {1});
  EXPECT_FALSE(w.Close());
}

TEST(Table, FailingInputPipeMakesCloseFail) {
  SequentialInt32VectorReader r("ark:printf 'a 1 2\\n'; exit 2 |");
  ASSERT_FALSE(r.Done());
  EXPECT_EQ(r.Key(), "a");
  r.Next();
  EXPECT_TRUE(r.Done());
  EXPECT_FALSE(r.Close());
}

TEST(Table, DiskFullIsDetected) {
  bool failed = false;
  try {
    Int32VectorWriter w("ark:/dev/full");
    std::vector<int32> big(1 << 20, 5);
    w.Write("a", big);
    w.Write("b", big);
    failed = !w.Close();
  } catch (const Error &) {
    failed = true;
  }
  EXPECT_TRUE(failed);
}

TEST(Table, EveryTruncationOfABinaryArchiveIsAnError) {
  VecMap data = SampleData();
  WriteAll("ark:" + Tmp("full.ark"), data);
  std::string full = Slurp(Tmp("full.ark"));
  // Offsets where a prefix is itself a complete archive of fewer objects.
  std::vector<size_t> complete;
  {
    Int32VectorWriter w("ark:" + Tmp("prefix.ark"));
    for (const auto &kv : data) {
      w.Write(kv.first, kv.second);
      w.Flush();
      complete.push_back(Slurp(Tmp("prefix.ark")).size());
    }
  }
  for (size_t len = 1; len < full.size(); len++) {
    bool is_complete =
        std::find(complete.begin(), complete.end(), len) != complete.end();
    {
      std::ofstream os(Tmp("trunc.ark"), std::ios::binary);
      os.write(full.data(), len);
    }
    bool threw = false;
    size_t n = 0;
    try {
      SequentialInt32VectorReader r("ark:" + Tmp("trunc.ark"));
      for (; !r.Done(); r.Next()) n++;
    } catch (const Error &e) {
      threw = true;
      EXPECT_NE(std::string(e.what()).find(Tmp("trunc.ark")), std::string::npos);
    }
    EXPECT_EQ(threw, !is_complete) << "prefix length " << len;
    // Permissive mode stops quietly and reports the error at Close().
    SequentialInt32VectorReader p("ark,p:" + Tmp("trunc.ark"));
    size_t np = 0;
    for (; !p.Done(); p.Next()) np++;
    EXPECT_EQ(p.Close(), is_complete) << "prefix length " << len;
  }
}

TEST(Table, ErrorNamesKeyAndOffset) {
  {
    std::ofstream os(Tmp("bad.ark"));
    os << "good 1 2\nbad 1 x 3\n";
  }
  try {
    SequentialInt32VectorReader r("ark:" + Tmp("bad.ark"));
    for (; !r.Done(); r.Next()) {
    }
    FAIL();
  } catch (const Error &e) {
    std::string w = e.what();
    EXPECT_NE(w.find("'bad'"), std::string::npos) << w;
    EXPECT_NE(w.find("byte offset 13"), std::string::npos) << w;
    EXPECT_NE(w.find("'x'"), std::string::npos) << w;
  }
}

TEST(Table, ScriptWithMissingFile) {
  {
    std::ofstream os(Tmp("missing.scp"));
    os << "a /nonexistent/file.ark:10\n";
  }
  EXPECT_THROW(ReadAll("scp:" + Tmp("missing.scp")), Error);
  SequentialInt32VectorReader p("scp,p:" + Tmp("missing.scp"));
  EXPECT_TRUE(p.Done());
  EXPECT_FALSE(p.Close());
}

TEST(Table, RangesOnlyForMatrices) {
  VecMap data = SampleData();
  WriteAll("ark,scp:" + Tmp("rg.ark") + "," + Tmp("rg.scp"), data);
  {
    std::ofstream os(Tmp("rg2.scp"));
    os << "a " << Tmp("rg.ark") << ":2[0:1]\n";
  }
  EXPECT_THROW(ReadAll("scp:" + Tmp("rg2.scp")), Error);
}

TEST(Table, InvalidSpecifiers) {
  SequentialInt32VectorReader r;
  EXPECT_FALSE(r.Open("foo.ark"));
  EXPECT_FALSE(r.Open("ark,zz:foo.ark"));
  EXPECT_FALSE(r.Open("ark:/nonexistent/foo.ark"));
  Int32VectorWriter w;
  EXPECT_FALSE(w.Open("ark:foo |"));
  EXPECT_FALSE(w.Open("ark,scp:only_one"));
  EXPECT_FALSE(w.Open("ark,scp:-,x.scp"));
  EXPECT_THROW(SequentialInt32VectorReader("nonsense"), Error);
}

TEST(Table, ClassifySpecifiers) {
  std::string f, g;
  RspecifierOptions ro;
  EXPECT_EQ(ClassifyRspecifier("ark,s,cs:-", &f, &ro), RspecifierType::kArchive);
  EXPECT_TRUE(ro.sorted && ro.called_sorted);
  EXPECT_EQ(f, "-");
  EXPECT_EQ(ClassifyRspecifier("scp,p:a b |", &f, &ro), RspecifierType::kScript);
  EXPECT_TRUE(ro.permissive);
  WspecifierOptions wo;
  EXPECT_EQ(ClassifyWspecifier("ark,t,f:-", &f, &g, &wo),
            WspecifierType::kArchive);
  EXPECT_FALSE(wo.binary);
  EXPECT_TRUE(wo.flush);
  EXPECT_EQ(ClassifyWspecifier("ark,scp:a.ark,a.scp", &f, &g, &wo),
            WspecifierType::kBoth);
  EXPECT_EQ(f, "a.ark");
  EXPECT_EQ(g, "a.scp");
}

TEST(Table, InvalidKeyIsRejected) {
  Int32VectorWriter w("ark:" + Tmp("k.ark"));
  EXPECT_THROW(w.Write("has space", {1}), Error);
  EXPECT_THROW(w.Write("", {1}), Error);
}

TEST(Table, TokenAndLineAndVectorVectorTables) {
  {
    TokenWriter w("ark,t:" + Tmp("tok.ark"));
    w.Write("u1", "M");
    w.Write("u2", "F");
  }
  EXPECT_EQ(Slurp(Tmp("tok.ark")), "u1 M\nu2 F\n");
  {
    std::ofstream os(Tmp("wav.scp"));
    os << "u1 sox a.wav -t wav - |\nu2   b.wav\n";
  }
  SequentialLineReader lr("ark:" + Tmp("wav.scp"));
  ASSERT_FALSE(lr.Done());
  EXPECT_EQ(lr.Value(), "sox a.wav -t wav - |");
  lr.Next();
  EXPECT_EQ(lr.Value(), "b.wav");
  std::vector<std::vector<int32>> vv = {{1, 2}, {}, {3}};
  {
    Int32VectorVectorWriter w("ark,t:" + Tmp("vv.ark"));
    w.Write("x", vv);
  }
  EXPECT_EQ(Slurp(Tmp("vv.ark")), "x 1 2 ; ; 3 ; \n");
  {
    Int32VectorVectorWriter w("ark:" + Tmp("vvb.ark"));
    w.Write("x", vv);
  }
  SequentialInt32VectorVectorReader r1("ark:" + Tmp("vv.ark"));
  EXPECT_EQ(r1.Value(), vv);
  SequentialInt32VectorVectorReader r2("ark:" + Tmp("vvb.ark"));
  EXPECT_EQ(r2.Value(), vv);
}

TEST(Table, BasicTypes) {
  {
    BaseFloatWriter w("ark,t:" + Tmp("f.ark"));
    w.Write("a", 1.5f);
    w.Write("b", -2e-5f);
  }
  EXPECT_EQ(Slurp(Tmp("f.ark")), "a 1.5 \nb -2e-05 \n");
  {
    BoolWriter w("ark:" + Tmp("bool.ark"));
    w.Write("a", true);
    w.Write("b", false);
  }
  SequentialBoolReader r("ark:" + Tmp("bool.ark"));
  EXPECT_TRUE(r.Value());
  r.Next();
  EXPECT_FALSE(r.Value());
  SequentialBaseFloatReader fr("ark:" + Tmp("f.ark"));
  EXPECT_FLOAT_EQ(fr.Value(), 1.5f);
}

TEST(Table, ScriptOnlyWriter) {
  {
    std::ofstream os(Tmp("targets.scp"));
    os << "a " << Tmp("obj_a.bin") << "\n";
  }
  Int32VectorWriter w("scp:" + Tmp("targets.scp"));
  w.Write("a", {4, 5});
  EXPECT_THROW(w.Write("nokey", {1}), Error);
  ASSERT_TRUE(w.Close());
  SequentialInt32VectorReader r("scp:" + Tmp("targets.scp"));
  EXPECT_EQ(r.Value(), std::vector<int32>({4, 5}));
}

}  // namespace
}  // namespace lipkit

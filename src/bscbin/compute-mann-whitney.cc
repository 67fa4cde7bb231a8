// bscbin/compute-mann-whitney.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <cstdio>
#include <iostream>

#include "base/log.h"
#include "bsc/mann-whitney.h"
#include "util/parse-options.h"
#include "util/text-utils.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Mann-Whitney U test of two independent samples (e.g. the scores of a\n"
        "subjective test), as scipy.stats.mannwhitneyu: ranks of ties are\n"
        "averaged; the p-value is exact when a sample has 8 or fewer values\n"
        "and there are no ties, otherwise from the normal approximation with\n"
        "tie-corrected variance and continuity correction (see --method).\n"
        "The samples are two text files of numbers, or, with --columns=a,b,\n"
        "two columns of one file (a field NA is a missing value); --column=2\n"
        "reads per-utterance tables such as compute-bsc-error writes.  Prints\n"
        "n1, n2, U1 (first sample), U2, U1/(n1*n2), method, z and p-value.\n"
        "\n"
        "Usage: compute-mann-whitney [options] <sample1-rxfilename> "
        "<sample2-rxfilename>\n"
        " or:   compute-mann-whitney [options] --columns=a,b "
        "<table-rxfilename>\n"
        "e.g.: compute-mann-whitney tests/data/mann-whitney/small_5_8.x "
        "tests/data/mann-whitney/small_5_8.y\n";
    ParseOptions po(usage);
    MannWhitneyOptions opts;
    std::string columns;
    int32 column = 0;
    opts.Register(&po);
    po.Register("columns", &columns,
                "Two 1-based column numbers 'a,b' of a single input file");
    po.Register("column", &column,
                "With two files: read this 1-based column of each (0: every "
                "number in the file)");
    po.Read(argc, argv);
    int32 want_args = columns.empty() ? 2 : 1;
    if (po.NumArgs() != want_args) {
      po.PrintUsage();
      return 1;
    }
    opts.Validate();
    if (!columns.empty() && column != 0)
      LK_ERR << "give --columns (one file) or --column (two files), not both";
    std::vector<double> x, y;
    if (columns.empty()) {
      x = ReadSample(po.GetArg(1), column);
      y = ReadSample(po.GetArg(2), column);
    } else {
      std::vector<std::string> f;
      SplitStringToVector(columns, ",", false, &f);
      int32 a, b;
      if (f.size() != 2 || !ConvertStringToInteger(f[0], &a) ||
          !ConvertStringToInteger(f[1], &b) || a < 1 || b < 1)
        LK_ERR << "--columns must be two 1-based column numbers 'a,b', got '"
               << columns << "'";
      x = ReadSample(po.GetArg(1), a);
      y = ReadSample(po.GetArg(1), b);
    }
    MannWhitneyResult r = MannWhitneyU(x, y, opts);
    std::printf("n1 %lld\nn2 %lld\nU1 %.1f\nU2 %.1f\nU1/(n1*n2) %.6f\n",
                static_cast<long long>(r.n1), static_cast<long long>(r.n2),
                r.u1, r.u2, r.u1 / (static_cast<double>(r.n1) * r.n2));
    std::printf("method %s\n", r.exact ? "exact" : "asymptotic");
    if (r.exact)
      std::printf("z NA\n");  // no normal approximation made
    else
      std::printf("z %.6f\n", r.z);
    std::printf("p-value %.10g\n", r.p_value);
    std::fflush(stdout);
    LK_LOG << "Mann-Whitney U test (" << opts.alternative << ", "
           << (r.exact ? "exact" : "asymptotic") << (r.has_ties ? ", ties" : "")
           << "): U1 = " << r.u1 << ", p = " << r.p_value;
    return 0;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}

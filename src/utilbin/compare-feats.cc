// utilbin/compare-feats.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <cstdio>
#include <iostream>

#include "base/log.h"
#include "matrix/matrix-compare.h"
#include "matrix/table-types.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Compare two tables of matrices key by key (same keys, same order,\n"
        "same sizes).  Prints one line per key and a summary to stdout:\n"
        "the maximum absolute difference, the maximum relative difference\n"
        "|a-b|/max(|a|,|b|), and ||a-b||/||a||.  Exits 1 if any key differs\n"
        "by more than --tolerance (see --tolerance-type), if the keys or\n"
        "sizes differ, or if NaNs do not match.\n"
        "\n"
        "Usage: compare-feats [options] <reference-rspecifier> "
        "<test-rspecifier>\n"
        "e.g.: compare-feats --tolerance=0.01 --tolerance-type=norm "
        "ark:fbank40_hamming_10ms.ark ark:formats/compressed_fbank40.ark\n";
    ParseOptions po(usage);
    double tolerance = 1e-4;
    std::string tolerance_type = "abs";
    bool per_key = true;
    po.Register("tolerance", &tolerance, "Largest difference allowed");
    po.Register("tolerance-type", &tolerance_type,
                "What --tolerance limits: abs (max |a-b|), rel (max "
                "|a-b|/max(|a|,|b|)) or norm (||a-b||/||a||)");
    po.Register("per-key", &per_key, "Print a line per key");
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    if (tolerance_type != "abs" && tolerance_type != "rel" &&
        tolerance_type != "norm")
      LK_ERR << "--tolerance-type must be abs, rel or norm, got '"
             << tolerance_type << "'";
    SequentialBaseFloatMatrixReader a(po.GetArg(1)), b(po.GetArg(2));
    int64 num_keys = 0, num_bad = 0;
    double max_abs = 0, max_rel = 0, max_norm = 0;
    for (; !a.Done() && !b.Done(); a.Next(), b.Next(), ++num_keys) {
      const std::string &key = a.Key();
      if (b.Key() != key)
        LK_ERR << "Key mismatch at entry " << num_keys << ": '" << key
               << "' in " << po.GetArg(1) << " but '" << b.Key() << "' in "
               << po.GetArg(2);
      const MatrixF &x = a.Value(), &y = b.Value();
      if (x.rows() != y.rows() || x.cols() != y.cols()) {
        LK_WARN << "Key '" << key << "': size " << x.rows() << " x "
                << x.cols() << " in " << po.GetArg(1) << " but " << y.rows()
                << " x " << y.cols() << " in " << po.GetArg(2);
        num_bad++;
        continue;
      }
      MatrixDiff d = CompareMatrices(x, y);
      double v = tolerance_type == "abs"   ? d.max_abs
                 : tolerance_type == "rel" ? d.max_rel
                                           : d.rel_norm;
      bool bad = v > tolerance || d.nan_mismatch > 0;
      if (per_key)
        std::printf("%s max-abs-diff %g max-rel-diff %g rel-norm-diff %g%s\n",
                    key.c_str(), d.max_abs, d.max_rel, d.rel_norm,
                    bad ? " FAIL" : "");
      if (bad) {
        num_bad++;
        LK_WARN << "Key '" << key << "' differs: max |a-b| = " << d.max_abs
                << " at row " << d.worst_row << ", column " << d.worst_col
                << "; " << tolerance_type << " difference " << v
                << " > tolerance " << tolerance
                << (d.nan_mismatch ? "; NaN mismatches: " : "")
                << (d.nan_mismatch ? std::to_string(d.nan_mismatch) : "");
      }
      max_abs = std::max(max_abs, d.max_abs);
      max_rel = std::max(max_rel, d.max_rel);
      max_norm = std::max(max_norm, d.rel_norm);
    }
    if (!a.Done() || !b.Done())
      LK_ERR << "Tables have different numbers of keys: "
             << (a.Done() ? po.GetArg(2) : po.GetArg(1)) << " has more (next: '"
             << (a.Done() ? b.Key() : a.Key()) << "')";
    bool ok = a.Close();
    ok = b.Close() && ok;
    std::printf("compared %lld keys: max-abs-diff %g max-rel-diff %g "
                "rel-norm-diff %g; %lld beyond tolerance %g (%s)\n",
                static_cast<long long>(num_keys), max_abs, max_rel, max_norm,
                static_cast<long long>(num_bad), tolerance,
                tolerance_type.c_str());
    std::fflush(stdout);
    if (num_keys == 0) LK_ERR << "No keys compared";
    return (ok && num_bad == 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}

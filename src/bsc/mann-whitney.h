// bsc/mann-whitney.h -- the Mann-Whitney U test of two independent samples.
//
// Follows scipy.stats.mannwhitneyu (scipy 1.10) so that results can be
// checked against it: U1 is the statistic of the first sample, ranks of tied
// values are averaged, and method "auto" takes the exact null distribution
// when at least one sample has 8 or fewer values and there are no ties, and
// otherwise the normal approximation with tie-corrected variance and (by
// default) a continuity correction of 0.5.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_BSC_MANN_WHITNEY_H_
#define LIPKIT_BSC_MANN_WHITNEY_H_

#include <string>
#include <vector>

#include "base/types.h"
#include "util/options-itf.h"

namespace lipkit {

struct MannWhitneyOptions {
  /// "two-sided", "less" or "greater" (the first sample stochastically
  /// less / greater than the second under the alternative).
  std::string alternative = "two-sided";
  /// "auto", "exact" or "asymptotic".
  std::string method = "auto";
  /// Subtract 0.5 from |U - mean| in the normal approximation.
  bool use_continuity = true;

  void Register(OptionsItf *opts);
  void Validate() const;
  std::string ToString() const;
};

struct MannWhitneyResult {
  int64 n1 = 0, n2 = 0;
  double u1 = 0.0;  ///< U of the first sample: #pairs x > y, ties count 1/2
  double u2 = 0.0;  ///< n1 * n2 - u1
  bool has_ties = false;
  bool exact = false;  ///< which method gave p_value
  double z = 0.0;      ///< standardised statistic (asymptotic only; else NaN)
  double p_value = 1.0;
};

/// Runs the test.  Throws if a sample is empty or holds a NaN.
MannWhitneyResult MannWhitneyU(const std::vector<double> &x,
                               const std::vector<double> &y,
                               const MannWhitneyOptions &opts);

/// P(U >= k) under the null hypothesis for samples of sizes m and n with no
/// ties (the exact distribution; costs O((m+n) * min(m,n)^2 * max(m,n))).
double MannWhitneyExactSf(int64 k, int32 m, int32 n);

/// Reads a sample from a text file: with column == 0 every whitespace-
/// separated number in the file, else field `column` (1-based) of each
/// line.  '#' starts a comment.  In column mode a field "NA" is a missing
/// value (skipped), so one file can hold samples of different sizes.
/// Errors (not a number, NaN, short line) name the file and the line.
std::vector<double> ReadSample(const std::string &rxfilename, int32 column);

}  // namespace lipkit

#endif  // LIPKIT_BSC_MANN_WHITNEY_H_

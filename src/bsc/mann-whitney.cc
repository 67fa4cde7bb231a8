// bsc/mann-whitney.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "bsc/mann-whitney.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "base/log.h"
#include "util/kaldi-io.h"
#include "util/text-utils.h"

namespace lipkit {

void MannWhitneyOptions::Register(OptionsItf *opts) {
  opts->Register("alternative", &alternative,
                 "Alternative hypothesis: two-sided, less (first sample "
                 "stochastically smaller) or greater");
  opts->Register("method", &method,
                 "p-value method: auto (exact when a sample has <= 8 values "
                 "and there are no ties, as scipy), exact or asymptotic");
  opts->Register("use-continuity", &use_continuity,
                 "Continuity correction (0.5) in the normal approximation");
}

void MannWhitneyOptions::Validate() const {
  if (alternative != "two-sided" && alternative != "less" &&
      alternative != "greater")
    LK_ERR << "--alternative must be two-sided, less or greater, got '"
           << alternative << "'";
  if (method != "auto" && method != "exact" && method != "asymptotic")
    LK_ERR << "--method must be auto, exact or asymptotic, got '" << method
           << "'";
}

std::string MannWhitneyOptions::ToString() const {
  std::ostringstream os;
  os << "--alternative=" << alternative << " --method=" << method
     << " --use-continuity=" << (use_continuity ? "true" : "false");
  return os.str();
}

double MannWhitneyExactSf(int64 k, int32 m, int32 n) {
  LK_ASSERT(m > 0 && n > 0);
  // The null distribution is symmetric in (m, n); the DP below is cheaper
  // with the smaller sample as the one being placed.
  if (m > n) std::swap(m, n);
  const int64 max_u = static_cast<int64>(m) * n;
  if (k <= 0) return 1.0;
  if (k > max_u) return 0.0;
  // The counts reach C(m+n, m); past double's range (and long before, in
  // time and memory) the normal approximation is the only sensible method.
  double log_total =
      std::lgamma(m + n + 1.0) - std::lgamma(m + 1.0) - std::lgamma(n + 1.0);
  if (log_total > 700.0 || static_cast<double>(m + 1) * (max_u + 1) > 2e8)
    LK_ERR << "samples of sizes " << m << " and " << n
           << " are too large for the exact Mann-Whitney distribution; use "
              "--method=asymptotic (or auto)";
  // Walk through the m + n ranks in order; count[a][u] is the number of
  // ways to have placed a values of the first sample among the ranks so far
  // with statistic u (each first-sample value adds the number of second-
  // sample values below it).  Counts reach C(m+n, m), which double holds
  // with full relative precision for any size this test is used at.
  std::vector<std::vector<double>> count(m + 1,
                                         std::vector<double>(max_u + 1, 0.0));
  count[0][0] = 1.0;
  const int32 total = m + n;
  for (int32 r = 0; r < total; ++r) {
    int32 a_hi = std::min(m - 1, r);
    int32 a_lo = std::max(0, r - n);
    // Descending a so count[a] is still the value before rank r.
    for (int32 a = a_hi; a >= a_lo; --a) {
      int64 below = r - a;  // second-sample values already placed
      if (below > n) continue;
      const std::vector<double> &src = count[a];
      std::vector<double> &dst = count[a + 1];
      int64 u_hi = static_cast<int64>(a) * below;
      for (int64 u = u_hi; u >= 0; --u)
        if (src[u] != 0.0) dst[u + below] += src[u];
    }
    // Placing a second-sample value keeps (a, u): nothing to do.  Rows that
    // can no longer reach m first-sample values are dropped.
    int32 a_min_next = std::max(0, r + 1 - n);
    for (int32 a = 0; a < a_min_next; ++a)
      std::fill(count[a].begin(), count[a].end(), 0.0);
  }
  const std::vector<double> &f = count[m];
  // P(U >= k) = P(U <= mn - k) by symmetry; summing the left tail from
  // small values keeps rounding low, as scipy does.
  double tail = 0.0, all = 0.0;
  for (int64 u = 0; u <= max_u; ++u) {
    all += f[u];
    if (u <= max_u - k) tail += f[u];
  }
  return tail / all;
}

MannWhitneyResult MannWhitneyU(const std::vector<double> &x,
                               const std::vector<double> &y,
                               const MannWhitneyOptions &opts) {
  opts.Validate();
  if (x.empty() || y.empty())
    LK_ERR << "Mann-Whitney U test needs two non-empty samples (sizes "
           << x.size() << " and " << y.size() << ")";
  MannWhitneyResult res;
  res.n1 = static_cast<int64>(x.size());
  res.n2 = static_cast<int64>(y.size());
  const int64 n = res.n1 + res.n2;
  std::vector<std::pair<double, int32>> all;  // value, sample (0 or 1)
  all.reserve(n);
  for (double v : x) all.emplace_back(v, 0);
  for (double v : y) all.emplace_back(v, 1);
  for (const auto &p : all)
    if (std::isnan(p.first)) LK_ERR << "NaN in Mann-Whitney sample";
  std::sort(
      all.begin(), all.end(),
      [](const std::pair<double, int32> &a, const std::pair<double, int32> &b) {
        return a.first < b.first;
      });
  // Average ranks over runs of equal values; accumulate the tie term.
  double r1 = 0.0, tie_term = 0.0;
  for (int64 i = 0; i < n;) {
    int64 j = i;
    while (j + 1 < n && all[j + 1].first == all[i].first) ++j;
    double t = static_cast<double>(j - i + 1);
    double rank = 0.5 * static_cast<double>(i + j) + 1.0;
    for (int64 k = i; k <= j; ++k)
      if (all[k].second == 0) r1 += rank;
    if (t > 1) {
      res.has_ties = true;
      tie_term += t * t * t - t;
    }
    i = j + 1;
  }
  const double n1 = static_cast<double>(res.n1),
               n2 = static_cast<double>(res.n2);
  res.u1 = r1 - n1 * (n1 + 1) / 2;
  res.u2 = n1 * n2 - res.u1;

  double u, factor;
  if (opts.alternative == "greater") {
    u = res.u1;
    factor = 1.0;
  } else if (opts.alternative == "less") {
    u = res.u2;
    factor = 1.0;
  } else {
    u = std::max(res.u1, res.u2);
    factor = 2.0;
  }

  std::string method = opts.method;
  if (method == "auto")
    method =
        ((res.n1 > 8 && res.n2 > 8) || res.has_ties) ? "asymptotic" : "exact";
  double p;
  if (method == "exact") {
    // As scipy, the exact distribution is that of untied data; with ties
    // (only when --method=exact is forced) U may be a half-integer and is
    // truncated.
    res.exact = true;
    res.z = std::numeric_limits<double>::quiet_NaN();
    if (res.n1 > std::numeric_limits<int32>::max() / 2 ||
        res.n2 > std::numeric_limits<int32>::max() / 2)
      LK_ERR << "samples too large for the exact test";
    p = MannWhitneyExactSf(static_cast<int64>(u), static_cast<int32>(res.n1),
                           static_cast<int32>(res.n2));
  } else {
    res.exact = false;
    double nn = static_cast<double>(n);
    double mu = n1 * n2 / 2;
    double s =
        std::sqrt(n1 * n2 / 12 * ((nn + 1) - tie_term / (nn * (nn - 1))));
    double num = u - mu;
    if (opts.use_continuity) num -= 0.5;
    // 0/0 (every value equal, no continuity correction) stays NaN, as in
    // scipy; -0.5/0 gives z = -inf and p = 1.
    res.z = num / s;
    p = 0.5 * std::erfc(res.z / std::sqrt(2.0));
  }
  p *= factor;
  if (p > 1.0) p = 1.0;  // U = mn/2 in the two-sided exact test
  if (p < 0.0) p = 0.0;
  res.p_value = p;
  return res;
}

std::vector<double> ReadSample(const std::string &rxfilename, int32 column) {
  if (column < 0) LK_ERR << "column must be >= 0, got " << column;
  std::string text = ReadWholeFile(rxfilename);
  std::string where = PrintableRxfilename(rxfilename);
  std::vector<double> out;
  std::istringstream is(text);
  std::string line;
  int32 line_no = 0;
  while (std::getline(is, line)) {
    ++line_no;
    size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::vector<std::string> fields;
    SplitStringToVector(line, " \t\r", true, &fields);
    if (fields.empty()) continue;
    std::vector<std::string> wanted;
    if (column == 0) {
      wanted = fields;
    } else {
      if (static_cast<int32>(fields.size()) < column)
        LK_ERR << where << ":" << line_no << ": expected at least " << column
               << " fields, got " << fields.size();
      if (fields[column - 1] == "NA") continue;
      wanted.push_back(fields[column - 1]);
    }
    for (const std::string &f : wanted) {
      double v;
      if (!ConvertStringToReal(f, &v))
        LK_ERR << where << ":" << line_no << ": expected a number, got '" << f
               << "'";
      if (!std::isfinite(v))
        LK_ERR << where << ":" << line_no << ": value '" << f
               << "' is not finite";
      out.push_back(v);
    }
  }
  if (out.empty()) LK_ERR << where << ": no values in sample";
  return out;
}

}  // namespace lipkit

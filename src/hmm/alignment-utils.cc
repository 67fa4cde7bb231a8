// hmm/alignment-utils.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "hmm/alignment-utils.h"

#include <cmath>
#include <sstream>

#include "base/log.h"
#include "util/kaldi-io.h"
#include "util/text-utils.h"

namespace lipkit {

void ReadTransitionModel(const std::string &rxfilename, TransitionModel *tm) {
  bool binary;
  Input in(rxfilename, &binary);
  try {
    tm->Read(in.Stream(), binary);
  } catch (const Error &e) {
    LK_ERR << "Reading transition model from "
           << PrintableRxfilename(rxfilename) << ": " << e.message();
  }
}

bool CheckAlignment(const TransitionModel &tm, const std::vector<int32> &ali,
                    std::string *error) {
  for (size_t t = 0; t < ali.size(); ++t)
    if (!tm.IsTransitionId(ali[t])) {
      *error = "frame " + std::to_string(t) + " has " + std::to_string(ali[t]) +
               ", not a transition-id (1.." +
               std::to_string(tm.NumTransitionIds()) + ")";
      return false;
    }
  return true;
}

bool AlignmentToPhones(const TransitionModel &tm, const std::vector<int32> &ali,
                       std::vector<std::pair<int32, int32>> *phone_lengths) {
  std::vector<std::vector<int32>> split;
  bool ok = SplitToPhones(tm, ali, &split);
  phone_lengths->clear();
  for (const auto &s : split)
    phone_lengths->emplace_back(tm.TransitionIdToPhone(s[0]),
                                static_cast<int32>(s.size()));
  return ok;
}

namespace {
bool IsIntegerRate(double r) {
  return r >= 1.0 && r <= 1.0e7 && r == std::floor(r);
}
}  // namespace

int64 ResampledLength(int64 num_frames, double in_rate, double out_rate) {
  LK_ASSERT(in_rate > 0.0 && out_rate > 0.0 && num_frames >= 0);
  if (IsIntegerRate(in_rate) && IsIntegerRate(out_rate)) {
    // Output frames j with (2j + 1) * in < 2 * T * out.
    int64 in = static_cast<int64>(in_rate), out = static_cast<int64>(out_rate);
    int64 num = 2 * num_frames * out - in;
    if (num <= 0) return 0;
    return (num + 2 * in - 1) / (2 * in);
  }
  int64 n = static_cast<int64>(std::floor(num_frames * out_rate / in_rate)) + 1;
  while (n > 0 && std::floor((n - 0.5L) * in_rate / out_rate) >= num_frames) --n;
  while (std::floor((n + 0.5L) * in_rate / out_rate) < num_frames) ++n;
  return n;
}

void ResampleAlignment(const std::vector<int32> &in, double in_rate,
                       double out_rate, std::vector<int32> *out) {
  if (!(in_rate > 0.0) || !(out_rate > 0.0))
    LK_ERR << "ResampleAlignment: frame rates must be positive, got "
           << in_rate << " and " << out_rate;
  const int64 T = static_cast<int64>(in.size());
  const int64 n = ResampledLength(T, in_rate, out_rate);
  out->resize(n);
  const bool exact = IsIntegerRate(in_rate) && IsIntegerRate(out_rate);
  const int64 ir = static_cast<int64>(in_rate), orate = static_cast<int64>(out_rate);
  for (int64 j = 0; j < n; ++j) {
    int64 i = exact ? ((2 * j + 1) * ir) / (2 * orate)
                    : static_cast<int64>(std::floor((j + 0.5L) * in_rate / out_rate));
    LK_ASSERT(i >= 0 && i < T);
    (*out)[j] = in[i];
  }
}

void ReadSymbolTable(const std::string &rxfilename,
                     std::map<int32, std::string> *id2sym) {
  Input in(rxfilename);
  std::string line;
  int32 line_no = 0;
  id2sym->clear();
  while (std::getline(in.Stream(), line)) {
    ++line_no;
    std::vector<std::string> f;
    SplitStringToVector(line, " \t\r", true, &f);
    if (f.empty()) continue;
    int32 id;
    if (f.size() != 2 || !ConvertStringToInteger(f[1], &id) || id < 0)
      LK_ERR << "Symbol table " << PrintableRxfilename(rxfilename) << " line "
             << line_no << ": expected '<symbol> <id>', got '" << line << "'";
    (*id2sym)[id] = f[0];
  }
}

std::string FormatAlignment(const TransitionModel &tm,
                            const std::map<int32, std::string> &phone_names,
                            const std::string &key,
                            const std::vector<int32> &ali) {
  std::vector<std::vector<int32>> split;
  SplitToPhones(tm, ali, &split);
  std::string ids_line = key + "  ", phones_line = key + "  ";
  for (const auto &s : split) {
    std::ostringstream ss;
    ss << "[ ";
    for (int32 tid : s) ss << tid << " ";
    ss << "] ";
    std::string ids = ss.str();
    int32 phone = tm.TransitionIdToPhone(s[0]);
    auto it = phone_names.find(phone);
    std::string name =
        (it == phone_names.end() ? std::to_string(phone) : it->second) + " ";
    size_t len = std::max(ids.size(), name.size());
    ids.resize(len, ' ');
    name.resize(len, ' ');
    ids_line += ids;
    phones_line += name;
  }
  return ids_line + "\n" + phones_line + "\n\n";
}

}  // namespace lipkit

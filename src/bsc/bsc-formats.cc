// bsc/bsc-formats.cc
//
// nlohmann::json (Debian's nlohmann-json3-dev, header only) writes the JSON:
// it escapes strings correctly and keeps key order (ordered_json), and the
// glTF exporter needs the same library.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "bsc/bsc-formats.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "base/log.h"
#include "util/text-utils.h"

namespace lipkit {

const std::vector<std::string> &LiveLinkFaceColumns() {
  // The header row of the app's CSV export, after Timecode,BlendShapeCount.
  static const std::vector<std::string> kColumns = {"EyeBlinkLeft",
                                                    "EyeLookDownLeft",
                                                    "EyeLookInLeft",
                                                    "EyeLookOutLeft",
                                                    "EyeLookUpLeft",
                                                    "EyeSquintLeft",
                                                    "EyeWideLeft",
                                                    "EyeBlinkRight",
                                                    "EyeLookDownRight",
                                                    "EyeLookInRight",
                                                    "EyeLookOutRight",
                                                    "EyeLookUpRight",
                                                    "EyeSquintRight",
                                                    "EyeWideRight",
                                                    "JawForward",
                                                    "JawRight",
                                                    "JawLeft",
                                                    "JawOpen",
                                                    "MouthClose",
                                                    "MouthFunnel",
                                                    "MouthPucker",
                                                    "MouthRight",
                                                    "MouthLeft",
                                                    "MouthSmileLeft",
                                                    "MouthSmileRight",
                                                    "MouthFrownLeft",
                                                    "MouthFrownRight",
                                                    "MouthDimpleLeft",
                                                    "MouthDimpleRight",
                                                    "MouthStretchLeft",
                                                    "MouthStretchRight",
                                                    "MouthRollLower",
                                                    "MouthRollUpper",
                                                    "MouthShrugLower",
                                                    "MouthShrugUpper",
                                                    "MouthPressLeft",
                                                    "MouthPressRight",
                                                    "MouthLowerDownLeft",
                                                    "MouthLowerDownRight",
                                                    "MouthUpperUpLeft",
                                                    "MouthUpperUpRight",
                                                    "BrowDownLeft",
                                                    "BrowDownRight",
                                                    "BrowInnerUp",
                                                    "BrowOuterUpLeft",
                                                    "BrowOuterUpRight",
                                                    "CheekPuff",
                                                    "CheekSquintLeft",
                                                    "CheekSquintRight",
                                                    "NoseSneerLeft",
                                                    "NoseSneerRight",
                                                    "TongueOut",
                                                    "HeadYaw",
                                                    "HeadPitch",
                                                    "HeadRoll",
                                                    "LeftEyeYaw",
                                                    "LeftEyePitch",
                                                    "LeftEyeRoll",
                                                    "RightEyeYaw",
                                                    "RightEyePitch",
                                                    "RightEyeRoll"};
  return kColumns;
}

std::string FloatToShortestString(float v) {
  // Fixed notation: some CSV readers in animation tools do not take
  // exponents; BSCs are near [0, 1] so the text stays short.
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::fixed);
  if (res.ec != std::errc()) res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

std::string FormatLiveLinkTimecode(double seconds, double timecode_rate) {
  LK_ASSERT(seconds >= 0 && timecode_rate > 0);
  // Work in thousandths of a frame so that rounding carries correctly
  // into the seconds (59.9996 frames at 60 is the next second).
  double whole = std::floor(seconds + 1e-9);
  double frac_frames = (seconds - whole) * timecode_rate;
  if (frac_frames < 0) frac_frames = 0;
  long long milli = std::llround(frac_frames * 1000.0);
  long long per_second = std::llround(std::ceil(timecode_rate - 1e-9) * 1000.0);
  long long secs = static_cast<long long>(whole);
  if (milli >= per_second) {
    milli -= per_second;
    ++secs;
  }
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%02lld:%02lld:%02lld:%02lld.%03lld",
                secs / 3600, (secs / 60) % 60, secs % 60, milli / 1000,
                milli % 1000);
  return buf;
}

bool ParseLiveLinkTimecode(const std::string &timecode, double timecode_rate,
                           double *seconds, std::string *why) {
  std::vector<std::string> f;
  SplitStringToVector(timecode, ":", false, &f);
  if (f.size() != 4) {
    *why = "expected a timecode HH:MM:SS:FF.fff, got '" + timecode + "'";
    return false;
  }
  int64 h, m, s;
  double frames;
  if (!ConvertStringToInteger(f[0], &h) || !ConvertStringToInteger(f[1], &m) ||
      !ConvertStringToInteger(f[2], &s) ||
      !ConvertStringToReal(f[3], &frames) || h < 0 || m < 0 || m >= 60 ||
      s < 0 || s >= 60 || !(frames >= 0) || !std::isfinite(frames) ||
      f[3].find_first_not_of("0123456789.") != std::string::npos) {
    *why = "expected a timecode HH:MM:SS:FF.fff, got '" + timecode + "'";
    return false;
  }
  if (std::floor(frames) >= std::ceil(timecode_rate - 1e-9)) {
    std::ostringstream os;
    os << "frame field " << f[3] << " of timecode '" << timecode
       << "' is not below the timecode rate " << timecode_rate
       << " (is --timecode-rate right?)";
    *why = os.str();
    return false;
  }
  *seconds = h * 3600.0 + m * 60.0 + s + frames / timecode_rate;
  return true;
}

void ReadLiveLinkCsv(std::istream &is, const std::string &source,
                     double timecode_rate, LiveLinkTake *take) {
  take->columns.clear();
  take->times.clear();
  take->lost_times.clear();
  std::vector<std::vector<float>> rows;
  std::string line;
  int64 line_no = 0;
  std::map<std::string, int32> known;
  for (size_t k = 0; k < LiveLinkFaceColumns().size(); ++k)
    known[AsciiLower(LiveLinkFaceColumns()[k])] = static_cast<int32>(k);
  std::vector<std::string> f;
  size_t num_fields = 0;
  while (std::getline(is, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    SplitStringToVector(line, ",", false, &f);
    for (std::string &s : f) Trim(&s);
    if (take->columns.empty() && num_fields == 0) {
      if (f.size() < 3 || f[0] != "Timecode" || f[1] != "BlendShapeCount")
        LK_ERR << source << ":" << line_no
               << ": expected a Live Link Face header starting "
                  "'Timecode,BlendShapeCount,', got '"
               << line.substr(0, 60) << "'";
      std::map<std::string, size_t> seen;
      for (size_t k = 2; k < f.size(); ++k) {
        std::string lower = AsciiLower(f[k]);
        if (!known.count(lower))
          LK_ERR << source << ":" << line_no << ": unknown blendshape name '"
                 << f[k] << "' in column " << k + 1
                 << " (not a Live Link Face column)";
        if (seen.count(lower))
          LK_ERR << source << ":" << line_no << ": column '" << f[k]
                 << "' appears twice (columns " << seen[lower] + 1 << " and "
                 << k + 1 << ")";
        seen[lower] = k;
        take->columns.push_back(f[k]);
      }
      num_fields = f.size();
      continue;
    }
    // Where the app lost the face it writes the timecode and a count of 0.
    const bool lost = f.size() == 2 && f[1] == "0";
    if (f.size() != num_fields && !lost)
      LK_ERR << source << ":" << line_no << ": expected " << num_fields
             << " comma-separated fields as in the header, got " << f.size();
    double t;
    std::string why;
    if (!ParseLiveLinkTimecode(f[0], timecode_rate, &t, &why))
      LK_ERR << source << ":" << line_no << ": " << why;
    const double prev = std::max(take->times.empty() ? -1.0 : take->times.back(),
                                 take->lost_times.empty() ? -1.0 : take->lost_times.back());
    if (!(t > prev) && (!take->times.empty() || !take->lost_times.empty()))
      LK_ERR << source << ":" << line_no << ": timecode " << f[0]
             << " is not after the previous line's (timecodes must increase)";
    if (lost) {
      take->lost_times.push_back(t);
      continue;
    }
    int64 count;
    if (!ConvertStringToInteger(f[1], &count) ||
        count != static_cast<int64>(num_fields - 2))
      LK_ERR << source << ":" << line_no << ": BlendShapeCount is '" << f[1]
             << "' but the header has " << num_fields - 2 << " value columns";
    std::vector<float> row(num_fields - 2);
    for (size_t k = 2; k < num_fields; ++k) {
      float v;
      if (!ConvertStringToReal(f[k], &v) || !std::isfinite(v))
        LK_ERR << source << ":" << line_no << ": column " << k + 1 << " ("
               << take->columns[k - 2] << "): expected a finite number, got '"
               << f[k] << "'";
      row[k - 2] = v;
    }
    take->times.push_back(t);
    rows.push_back(std::move(row));
  }
  if (take->columns.empty()) LK_ERR << source << ": empty file, no header";
  if (rows.empty() && !take->lost_times.empty())
    LK_ERR << source << ": tracking was lost on all " << take->lost_times.size()
           << " lines (each is '<timecode>,0'): no face to import";
  if (rows.empty()) LK_ERR << source << ": no frames after the header";
  take->values.resize(rows.size(), take->columns.size());
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t k = 0; k < rows[i].size(); ++k) take->values(i, k) = rows[i][k];
}

void FillLostLiveLinkRows(LostRowFill fill, LiveLinkTake *take) {
  if (take->lost_times.empty()) return;
  LK_ASSERT(!take->times.empty());
  std::vector<double> times;
  std::vector<int64> src;  // row of values for each output time
  size_t i = 0, l = 0;
  const std::vector<double> &lost = take->lost_times;
  while (i < take->times.size() || l < lost.size()) {
    if (l >= lost.size() || (i < take->times.size() && take->times[i] < lost[l])) {
      times.push_back(take->times[i]);
      src.push_back(static_cast<int64>(i));
      ++i;
      continue;
    }
    // A lost time: before the first tracked line it takes the first, after
    // the last the last; inside a gap, with kHold, the one before it.  With
    // kInterpolate an inner lost time adds nothing (the resampler
    // interpolates between the tracked lines around it).
    const bool before = (i == 0), after = (i >= take->times.size());
    if (before || after || fill == LostRowFill::kHold) {
      times.push_back(lost[l]);
      src.push_back(before ? 0 : static_cast<int64>(i) - 1);
    }
    ++l;
  }
  MatrixF values(times.size(), take->values.cols());
  for (size_t r = 0; r < times.size(); ++r) values.row(r) = take->values.row(src[r]);
  take->times = std::move(times);
  take->values = std::move(values);
  take->lost_times.clear();
}

void ResampleLinear(const std::vector<double> &times, const MatrixF &values,
                    double frame_rate, MatrixF *out) {
  LK_ASSERT(!times.empty() &&
            static_cast<int64>(times.size()) == values.rows());
  LK_ASSERT(frame_rate > 0);
  const double t0 = times.front();
  // The small slack keeps a last sample that sits on a frame time (up to
  // rounding of the timecode) as a frame.
  int64 num_out =
      static_cast<int64>(std::floor((times.back() - t0) * frame_rate + 1e-6)) +
      1;
  out->resize(num_out, values.cols());
  size_t i = 0;
  for (int64 k = 0; k < num_out; ++k) {
    double t = t0 + static_cast<double>(k) / frame_rate;
    while (i + 1 < times.size() && times[i + 1] <= t) ++i;
    if (i + 1 >= times.size()) {
      out->row(k) = values.row(times.size() - 1);
      continue;
    }
    // A frame time within 1 us of a sample takes the sample as it is:
    // t0 + k / rate and a parsed timecode differ by rounding only, and
    // timecodes resolve 1/1000 frame (>= 8 us), so nothing real is lost.
    const double kSnap = 1e-6;
    if (std::fabs(t - times[i]) <= kSnap) {
      out->row(k) = values.row(i);
      continue;
    }
    if (std::fabs(times[i + 1] - t) <= kSnap) {
      out->row(k) = values.row(i + 1);
      continue;
    }
    double w = (t - times[i]) / (times[i + 1] - times[i]);
    for (int64 j = 0; j < values.cols(); ++j) {
      double a = values(i, j), b = values(i + 1, j);
      (*out)(k, j) = static_cast<float>(a + (b - a) * w);
    }
  }
}

void LiveLinkTakeToBsc(const LiveLinkTake &take, const BscNames &names,
                       double frame_rate, const std::string &source,
                       MatrixF *bsc) {
  std::map<std::string, int32> col;
  for (size_t k = 0; k < take.columns.size(); ++k)
    col[AsciiLower(take.columns[k])] = static_cast<int32>(k);
  MatrixF picked(take.values.rows(), names.Dim());
  for (int32 j = 0; j < names.Dim(); ++j) {
    auto it = col.find(AsciiLower(names.Name(j)));
    if (it == col.end())
      LK_ERR << source << ": no column for blendshape '" << names.Name(j)
             << "' of " << names.Source();
    picked.col(j) = take.values.col(it->second);
  }
  ResampleLinear(take.times, picked, frame_rate, bsc);
}

LiveLinkCsvStream::LiveLinkCsvStream(const BscNames &names, double frame_rate,
                                     double timecode_rate, double start_seconds)
    : frame_rate_(frame_rate),
      timecode_rate_(timecode_rate),
      start_seconds_(start_seconds) {
  const std::vector<std::string> &cols = LiveLinkFaceColumns();
  src_.assign(cols.size(), -1);
  std::vector<bool> used(names.Dim(), false);
  for (int32 k = 0; k < kLiveLinkNumBlendshapes; ++k) {
    src_[k] = names.IndexIgnoreCase(cols[k]);
    if (src_[k] >= 0) used[src_[k]] = true;
  }
  for (int32 j = 0; j < names.Dim(); ++j)
    if (!used[j])
      LK_ERR << "blendshape '" << names.Name(j) << "' of " << names.Source()
             << " is not a Live Link Face blendshape and would be lost";
}

void LiveLinkCsvStream::Header(std::ostream &os) const {
  os << "Timecode,BlendShapeCount";
  for (const std::string &c : LiveLinkFaceColumns()) os << ',' << c;
  os << '\n';
}

void LiveLinkCsvStream::Row(int64 t, const float *values,
                            std::ostream &os) const {
  os << FormatLiveLinkTimecode(start_seconds_ + t / frame_rate_, timecode_rate_)
     << ',' << src_.size();
  for (size_t k = 0; k < src_.size(); ++k) {
    os << ',';
    if (src_[k] >= 0)
      os << FloatToShortestString(values[src_[k]]);
    else
      os << '0';
  }
  os << '\n';
}

void WriteLiveLinkCsv(const MatrixF &bsc, const BscNames &names,
                      double frame_rate, double timecode_rate,
                      double start_seconds, std::ostream &os) {
  if (bsc.cols() != names.Dim())
    LK_ERR << "BSC matrix has " << bsc.cols() << " columns but "
           << names.Source() << " has " << names.Dim() << " names";
  LiveLinkCsvStream stream(names, frame_rate, timecode_rate, start_seconds);
  stream.Header(os);
  for (int64 t = 0; t < bsc.rows(); ++t) stream.Row(t, bsc.row(t).data(), os);
}

void WriteBscCsv(const MatrixF &bsc, const BscNames &names, double frame_rate,
                 std::ostream &os) {
  if (bsc.cols() != names.Dim())
    LK_ERR << "BSC matrix has " << bsc.cols() << " columns but "
           << names.Source() << " has " << names.Dim() << " names";
  os << "frame,time";
  for (const std::string &n : names.Names()) os << ',' << n;
  os << '\n';
  char buf[32];
  for (int64 t = 0; t < bsc.rows(); ++t) {
    std::snprintf(buf, sizeof(buf), "%.6f", t / frame_rate);
    os << t << ',' << buf;
    for (int64 j = 0; j < bsc.cols(); ++j)
      os << ',' << FloatToShortestString(bsc(t, j));
    os << '\n';
  }
}

void WriteBscJson(const std::string &key, const MatrixF &bsc,
                  const BscNames &names, double frame_rate, std::ostream &os) {
  if (bsc.cols() != names.Dim())
    LK_ERR << "BSC matrix has " << bsc.cols() << " columns but "
           << names.Source() << " has " << names.Dim() << " names";
  nlohmann::ordered_json j;
  j["key"] = key;
  j["frame_rate"] = frame_rate;
  j["num_frames"] = bsc.rows();
  j["duration"] = bsc.rows() / frame_rate;
  j["names"] = names.Names();
  nlohmann::ordered_json frames = nlohmann::ordered_json::array();
  for (int64 t = 0; t < bsc.rows(); ++t) {
    nlohmann::ordered_json row = nlohmann::ordered_json::array();
    // Via the shortest decimal so that 0.1f is written 0.1, not
    // 0.10000000149011612 (the double nearest the float).
    for (int64 c = 0; c < bsc.cols(); ++c)
      row.push_back(
          std::strtod(FloatToShortestString(bsc(t, c)).c_str(), nullptr));
    frames.push_back(std::move(row));
  }
  j["frames"] = std::move(frames);
  os << j.dump() << '\n';
}

}  // namespace lipkit

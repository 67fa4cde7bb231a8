// bsc/bsc-mouth-shapes.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "bsc/bsc-mouth-shapes.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <utility>

#include "base/log.h"
#include "bsc/bsc-visemes.h"
#include "bsc/bsc-weight-table.h"
#include "util/kaldi-io.h"

namespace lipkit {

namespace {

const char kLetters[kNumMouthShapes + 1] = "ABCDEFGHX";


}  // namespace

char MouthShapeLetter(MouthShape s) { return kLetters[static_cast<int>(s)]; }

bool MouthShapeFromLetter(char c, MouthShape *s) {
  for (int i = 0; i < kNumMouthShapes; ++i)
    if (kLetters[i] == c) {
      *s = static_cast<MouthShape>(i);
      return true;
    }
  return false;
}

bool IsExtendedMouthShape(MouthShape s) {
  return s == MouthShape::G || s == MouthShape::H || s == MouthShape::X;
}

MouthShape BasicMouthShape(MouthShape s) {
  switch (s) {
    case MouthShape::G: return MouthShape::A;
    case MouthShape::H: return MouthShape::C;
    case MouthShape::X: return MouthShape::A;
    default: return s;
  }
}

MouthShapeSet::MouthShapeSet() { has_.fill(true); }

MouthShapeSet MouthShapeSet::FromExtended(const std::string &letters) {
  MouthShapeSet set;
  set.has_[static_cast<int>(MouthShape::G)] = false;
  set.has_[static_cast<int>(MouthShape::H)] = false;
  set.has_[static_cast<int>(MouthShape::X)] = false;
  for (char c : letters) {
    char u = (c >= 'a' && c <= 'z') ? static_cast<char>(c - 'a' + 'A') : c;
    MouthShape s;
    if (!MouthShapeFromLetter(u, &s) || !IsExtendedMouthShape(s))
      LK_ERR << "--extended-shapes takes the letters G, H and X (e.g. GHX, "
                "GX, or '' for the basic shapes A-F only), got '"
             << letters << "' ('" << c << "' is "
             << (MouthShapeFromLetter(u, &s) ? "a basic shape, always used"
                                             : "no mouth shape")
             << ")";
    if (set.has_[static_cast<int>(s)])
      LK_ERR << "--extended-shapes names " << u << " twice in '" << letters
             << "'";
    set.has_[static_cast<int>(s)] = true;
  }
  return set;
}

std::string MouthShapeSet::ExtendedLetters() const {
  std::string out;
  for (MouthShape s : {MouthShape::G, MouthShape::H, MouthShape::X})
    if (Has(s)) out += MouthShapeLetter(s);
  return out;
}

MouthShapeTable MouthShapeTable::Read(const std::string &rxfilename) {
  return Parse(ReadWholeFile(rxfilename), PrintableRxfilename(rxfilename));
}

MouthShapeTable MouthShapeTable::Parse(const std::string &text,
                                       const std::string &source) {
  WeightTable t = WeightTable::Parse(text, source, "pose", "shape");
  MouthShapeTable table;
  table.source_ = source;
  for (const WeightTableEntry &e : t.entries) {
    MouthShape shape;
    const std::string &label = e.name;
    const bool tag_ok = label.size() == 1 ||
                        (label.size() > 2 && label[1] == ':');
    if (!tag_ok || !MouthShapeFromLetter(label[0], &shape)) {
      std::string hint;
      MouthShape s;
      char u = (label[0] >= 'a' && label[0] <= 'z')
                   ? static_cast<char>(label[0] - 'a' + 'A')
                   : label[0];
      if (tag_ok && MouthShapeFromLetter(u, &s))
        hint = " (shape letters are upper case: '" + std::string(1, u) +
               label.substr(1) + "')";
      LK_ERR << t.Where(e) << ": expected a mouth shape A-H or X, "
             << "optionally with a tag (e.g. 'B' or 'B:IY'), got '" << label
             << "'" << hint;
    }
    table.labels_.push_back(label);
    table.pose_shapes_.push_back(shape);
  }
  ArkitPosesOfTable(t, "pose", &table.shapes_, &table.poses_);
  for (int i = 0; i < kNumMouthShapes; ++i) {
    MouthShape s = static_cast<MouthShape>(i);
    if (!IsExtendedMouthShape(s) && !table.HasPoseFor(s))
      LK_ERR << source << ": no pose for the basic mouth shape "
             << MouthShapeLetter(s) << " (each of A-F needs one)";
  }
  return table;
}

bool MouthShapeTable::HasPoseFor(MouthShape s) const {
  for (MouthShape p : pose_shapes_)
    if (p == s) return true;
  return false;
}

MouthShapeClassifier::MouthShapeClassifier(const MouthShapeTable &table,
                                           const BscNames &input)
    : input_dim_(input.Dim()), poses_(table.Poses()),
      pose_shapes_(table.PoseShapes()), input_names_(input.Names()) {
  ShapeColumns m = MatchShapeColumns(table.Shapes(), input);
  column_ = std::move(m.column);
  missing_ = std::move(m.missing);
  ignored_ = std::move(m.ignored);
  num_used_ = m.num_used;
}

void MouthShapeClassifier::Costs(const MatrixF &bsc, const MouthShapeSet &set,
                                 MatrixD *cost) const {
  if (bsc.cols() != input_dim_)
    LK_ERR << bsc.cols() << " columns, but the names have " << input_dim_;
  for (Eigen::Index t = 0; t < bsc.rows(); ++t)
    for (Eigen::Index c = 0; c < bsc.cols(); ++c)
      if (!std::isfinite(bsc(t, c)))
        LK_ERR << "non-finite value " << bsc(t, c) << " at frame " << t
               << ", column " << c << " (" << input_names_[c] << ")";
  const Eigen::Index S = poses_.rows(), P = poses_.cols();
  cost->setConstant(bsc.rows(), kNumMouthShapes,
                    std::numeric_limits<double>::infinity());
  VectorD f(S);
  for (Eigen::Index t = 0; t < bsc.rows(); ++t) {
    for (Eigen::Index k = 0; k < S; ++k)
      f(k) = column_[k] >= 0 ? static_cast<double>(bsc(t, column_[k])) : 0.0;
    for (Eigen::Index p = 0; p < P; ++p) {
      const double d = (poses_.col(p) - f).norm();
      const int s = static_cast<int>(set.Convert(pose_shapes_[p]));
      if (d < (*cost)(t, s)) (*cost)(t, s) = d;
    }
  }
}

std::vector<MouthShape> CheapestShapes(const MatrixD &cost) {
  std::vector<MouthShape> out(static_cast<size_t>(cost.rows()));
  for (Eigen::Index t = 0; t < cost.rows(); ++t) {
    int best = -1;
    for (int s = 0; s < kNumMouthShapes; ++s)
      if (std::isfinite(cost(t, s)) && (best < 0 || cost(t, s) < cost(t, best)))
        best = s;
    if (best < 0) LK_ERR << "frame " << t << ": no shape has a finite cost";
    out[t] = static_cast<MouthShape>(best);
  }
  return out;
}

std::vector<MouthRun> MergeMouthRuns(const std::vector<MouthShape> &frames) {
  std::vector<MouthRun> runs;
  for (size_t t = 0; t < frames.size(); ++t) {
    if (!runs.empty() && runs.back().shape == frames[t])
      ++runs.back().end;
    else
      runs.push_back({frames[t], static_cast<int32>(t),
                      static_cast<int32>(t + 1)});
  }
  return runs;
}

std::vector<MouthRun> EnforceMinHold(const std::vector<MouthRun> &in,
                                     const MatrixD &cost, int32 min_frames) {
  // Runs as a doubly linked list; the short ones in a set ordered by
  // (length, first frame), so the shortest (and of those the earliest) is
  // merged first.  Each merge removes at least one run.
  const int32 n = static_cast<int32>(in.size());
  if (min_frames <= 1 || n <= 1) return in;
  std::vector<MouthRun> run(in);
  std::vector<int32> prev(n), next(n);
  std::vector<bool> alive(n, true);
  for (int32 i = 0; i < n; ++i) {
    prev[i] = i - 1;
    next[i] = i + 1 < n ? i + 1 : -1;
  }
  typedef std::pair<int32, int32> Key;  // (length, begin)
  std::set<std::pair<Key, int32>> pending;
  auto key = [&run](int32 i) { return Key(run[i].end - run[i].begin, run[i].begin); };
  auto update = [&](int32 i, const Key &old_key) {
    pending.erase({old_key, i});
    if (run[i].end - run[i].begin < min_frames) pending.insert({key(i), i});
  };
  for (int32 i = 0; i < n; ++i)
    if (run[i].end - run[i].begin < min_frames) pending.insert({key(i), i});
  int32 num_alive = n;
  // Cost of relabelling run i's frames as shape s.
  auto relabel_cost = [&](int32 i, MouthShape s) {
    double c = 0;
    for (int32 t = run[i].begin; t < run[i].end; ++t)
      c += cost(t, static_cast<int>(s));
    return c;
  };
  // Folds run j (a neighbour of i with the same shape) into i.
  auto absorb = [&](int32 i, int32 j) {
    const Key old_i = key(i);
    pending.erase({key(j), j});
    run[i].begin = std::min(run[i].begin, run[j].begin);
    run[i].end = std::max(run[i].end, run[j].end);
    if (prev[i] == j) {
      prev[i] = prev[j];
      if (prev[j] >= 0) next[prev[j]] = i;
    } else {
      next[i] = next[j];
      if (next[j] >= 0) prev[next[j]] = i;
    }
    alive[j] = false;
    --num_alive;
    update(i, old_i);
  };
  while (!pending.empty() && num_alive > 1) {
    const int32 r = pending.begin()->second;
    const int32 l = prev[r], rt = next[r];
    int32 target;
    if (l < 0) {
      target = rt;
    } else if (rt < 0) {
      target = l;
    } else {
      target = relabel_cost(r, run[rt].shape) < relabel_cost(r, run[l].shape)
                   ? rt : l;
    }
    run[r].shape = run[target].shape;
    absorb(target, r);
    // The target now borders r's other neighbour; join it if it is alike.
    const int32 other = (target == l) ? rt : l;
    if (other >= 0 && alive[other] && run[other].shape == run[target].shape)
      absorb(target, other);
  }
  std::vector<MouthRun> out;
  int32 first = -1;
  for (int32 i = 0; i < n; ++i)
    if (alive[i] && prev[i] < 0) first = i;
  for (int32 i = first; i >= 0; i = next[i]) out.push_back(run[i]);
  return out;
}

int32 MinHoldFrames(double seconds, double frame_rate) {
  if (!(seconds > 0)) return 0;
  return static_cast<int32>(std::ceil(seconds * frame_rate - 1e-9));
}

int64 FrameToCentiseconds(int64 k, double frame_rate) {
  return static_cast<int64>(
      std::floor(100.0 * static_cast<double>(k) / frame_rate + 1e-6));
}

std::vector<MouthCue> RunsToCues(const std::vector<MouthRun> &runs,
                                 double frame_rate) {
  std::vector<MouthCue> cues;
  for (const MouthRun &r : runs) {
    MouthCue c{r.shape, FrameToCentiseconds(r.begin, frame_rate),
               FrameToCentiseconds(r.end, frame_rate)};
    if (c.end <= c.start) continue;
    if (!cues.empty() && cues.back().shape == c.shape)
      cues.back().end = c.end;
    else
      cues.push_back(c);
  }
  return cues;
}

std::string FormatCentiseconds(int64 cs) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%lld.%02lld",
                static_cast<long long>(cs / 100),
                static_cast<long long>(cs % 100));
  return buf;
}

namespace {

// The closed mouth of an empty animation and of TSV's last line.
char ClosedLetter(const MouthShapeSet &set) {
  return MouthShapeLetter(set.Convert(MouthShape::X));
}

// Rhubarb's exporters write a zero-length closed mouth for no cues.
std::vector<MouthCue> CuesOrDummy(const RhubarbAnimation &anim) {
  if (!anim.cues.empty()) return anim.cues;
  return {MouthCue{anim.shapes.Convert(MouthShape::X), 0, 0}};
}

}  // namespace

void WriteRhubarbTsv(const RhubarbAnimation &anim, std::ostream &os) {
  for (const MouthCue &c : anim.cues)
    os << FormatCentiseconds(c.start) << '\t' << MouthShapeLetter(c.shape)
       << '\n';
  os << FormatCentiseconds(anim.duration) << '\t' << ClosedLetter(anim.shapes)
     << '\n';
}

void WriteRhubarbJson(const RhubarbAnimation &anim, std::ostream &os) {
  os << "{\n"
     << "  \"metadata\": {\n"
     << "    \"soundFile\": \"" << EscapeRhubarbJson(anim.sound_file)
     << "\",\n"
     << "    \"duration\": " << FormatCentiseconds(anim.duration) << "\n"
     << "  },\n"
     << "  \"mouthCues\": [\n";
  const std::vector<MouthCue> cues = CuesOrDummy(anim);
  for (size_t i = 0; i < cues.size(); ++i)
    os << (i == 0 ? "" : ",\n") << "    { \"start\": "
       << FormatCentiseconds(cues[i].start)
       << ", \"end\": " << FormatCentiseconds(cues[i].end)
       << ", \"value\": \"" << MouthShapeLetter(cues[i].shape) << "\" }";
  os << "\n  ]\n}\n";
}

void WriteRhubarbXml(const RhubarbAnimation &anim, std::ostream &os) {
  os << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
     << "<rhubarbResult>\n"
     << "  <metadata>\n";
  if (anim.sound_file.empty())
    os << "    <soundFile/>\n";
  else
    os << "    <soundFile>" << EscapeRhubarbXml(anim.sound_file)
       << "</soundFile>\n";
  os << "    <duration>" << FormatCentiseconds(anim.duration)
     << "</duration>\n"
     << "  </metadata>\n"
     << "  <mouthCues>\n";
  for (const MouthCue &c : CuesOrDummy(anim))
    os << "    <mouthCue start=\"" << FormatCentiseconds(c.start)
       << "\" end=\"" << FormatCentiseconds(c.end) << "\">"
       << MouthShapeLetter(c.shape) << "</mouthCue>\n";
  os << "  </mouthCues>\n"
     << "</rhubarbResult>\n";
}

std::string EscapeRhubarbJson(const std::string &utf8) {
  std::string out;
  const size_t n = utf8.size();
  auto byte = [&utf8](size_t i) {
    return static_cast<unsigned char>(utf8[i]);
  };
  auto unit = [&out](uint32 u) {
    char buf[16];
    std::snprintf(buf, sizeof(buf), "\\u%04x", u);
    out += buf;
  };
  for (size_t i = 0; i < n;) {
    const unsigned char b = byte(i);
    uint32 cp;
    size_t len;
    if (b < 0x80) {
      cp = b, len = 1;
    } else if ((b & 0xE0) == 0xC0) {
      cp = b & 0x1F, len = 2;
    } else if ((b & 0xF0) == 0xE0) {
      cp = b & 0x0F, len = 3;
    } else if ((b & 0xF8) == 0xF0) {
      cp = b & 0x07, len = 4;
    } else {
      LK_ERR << "not valid UTF-8 (byte " << static_cast<int>(b)
             << " at offset " << i << "): '" << utf8 << "'";
    }
    if (i + len > n)
      LK_ERR << "not valid UTF-8 (truncated sequence at offset " << i
             << "): '" << utf8 << "'";
    for (size_t k = 1; k < len; ++k) {
      if ((byte(i + k) & 0xC0) != 0x80)
        LK_ERR << "not valid UTF-8 (bad continuation at offset " << i + k
               << "): '" << utf8 << "'";
      cp = (cp << 6) | (byte(i + k) & 0x3F);
    }
    static const uint32 kMin[5] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < kMin[len] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))
      LK_ERR << "not valid UTF-8 (bad code point at offset " << i << "): '"
             << utf8 << "'";
    i += len;
    switch (cp) {
      case '"': out += "\\\""; continue;
      case '\\': out += "\\\\"; continue;
      case '\b': out += "\\b"; continue;
      case '\f': out += "\\f"; continue;
      case '\n': out += "\\n"; continue;
      case '\r': out += "\\r"; continue;
      case '\t': out += "\\t"; continue;
      default: break;
    }
    if (cp >= 0x20 && cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x10000) {
      unit(cp);
    } else {
      const uint32 v = cp - 0x10000;
      unit(0xD800 + (v >> 10));
      unit(0xDC00 + (v & 0x3FF));
    }
  }
  return out;
}

std::string EscapeRhubarbXml(const std::string &s) {
  if (s.empty()) return s;
  if (s.find_first_not_of(' ') == std::string::npos)
    return "&#32;" + std::string(s.size() - 1, ' ');
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      case '\t': out += "&#9;"; break;
      case '\n': out += "&#10;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace lipkit

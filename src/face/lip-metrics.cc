// face/lip-metrics.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "face/lip-metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "base/log.h"

namespace lipkit {

void LipMetricsOptions::Register(OptionsItf *opts) {
  opts->Register("lip-landmarks", &lip_landmarks,
                 "Landmark indices (0-based, \"a:b\" or \"a,b,...\") of the outer lip "
                 "contour, in order around the mouth; the lip vertices lie inside it");
  opts->Register("opening-landmarks", &opening_landmarks,
                 "Two landmark indices, the inner upper and inner lower lip midpoints, "
                 "whose distance is the mouth opening");
  opts->Register("lip-depth-mm", &lip_depth_mm,
                 "Vertices more than this behind the contour (the mouth cavity, teeth) "
                 "are not lip vertices, mm");
  opts->Register("closed-mm", &closed_mm,
                 "A mouth opening below this counts as closed lips, mm");
  opts->Register("open-mm", &open_mm,
                 "A mouth opening of at least this counts as lips apart, mm");
}

void LipMetricsOptions::Validate() const {
  if (!(lip_depth_mm > 0)) LK_ERR << "--lip-depth-mm must be positive, got " << lip_depth_mm;
  if (!(closed_mm > 0 && closed_mm <= 100))
    LK_ERR << "--closed-mm must be in (0, 100] mm, got " << closed_mm;
  if (!(open_mm >= closed_mm && open_mm <= 100))
    LK_ERR << "--open-mm must be in [--closed-mm, 100] mm, got " << open_mm;
  if (!(lip_depth_mm <= 1000)) LK_ERR << "--lip-depth-mm must be at most 1000, got " << lip_depth_mm;
  if (ParseIndexList(opening_landmarks, "--opening-landmarks").size() != 2)
    LK_ERR << "--opening-landmarks needs exactly two indices, got '" << opening_landmarks << "'";
  if (ParseIndexList(lip_landmarks, "--lip-landmarks").size() < 3)
    LK_ERR << "--lip-landmarks needs at least three indices, got '" << lip_landmarks << "'";
}

std::vector<int32> SelectLipVertices(const BlendshapeModel &model,
                                     const std::vector<int32> &contour_landmarks,
                                     float depth_mm) {
  if (contour_landmarks.size() < 3)
    LK_ERR << "the lip contour needs at least 3 landmarks, got " << contour_landmarks.size();
  const MatrixF &b0 = model.Neutral();
  std::vector<float> px, py;
  float zmin = std::numeric_limits<float>::infinity();
  for (int32 l : contour_landmarks) {
    if (l < 0 || l >= model.NumLandmarks())
      LK_ERR << "lip landmark " << l << " is out of range: the model has "
             << model.NumLandmarks() << " landmarks";
    int32 v = model.Landmarks()[l];
    px.push_back(b0(v, 0));
    py.push_back(b0(v, 1));
    zmin = std::min(zmin, b0(v, 2));
  }
  std::vector<int32> out;
  const size_t n = px.size();
  for (int32 v = 0; v < model.NumVertices(); ++v) {
    float x = b0(v, 0), y = b0(v, 1);
    if (b0(v, 2) < zmin - depth_mm) continue;
    // Even-odd rule: count the contour edges a ray to +x crosses.
    bool inside = false;
    for (size_t i = 0, j = n - 1; i < n; j = i++) {
      if ((py[i] > y) != (py[j] > y) &&
          x < (px[j] - px[i]) * (y - py[i]) / (py[j] - py[i]) + px[i])
        inside = !inside;
    }
    if (inside) out.push_back(v);
  }
  if (out.empty())
    LK_ERR << "no mesh vertex lies inside the lip contour (landmarks "
           << contour_landmarks.front() << ".." << contour_landmarks.back()
           << "): check --lip-landmarks against the model's landmarks";
  return out;
}

namespace {

// Positions of `verts` under coefficients x, as a |verts| x 3 matrix.
void EvaluateVertices(const BlendshapeModel &model, const std::vector<int32> &verts,
                      const Eigen::VectorXf &x, Eigen::MatrixXf *out) {
  const MatrixF &b0 = model.Neutral();
  const MatrixF &B = model.Deltas();
  out->resize(verts.size(), 3);
  for (size_t i = 0; i < verts.size(); ++i)
    for (int c = 0; c < 3; ++c)
      (*out)(i, c) = b0(verts[i], c) + B.row(3 * verts[i] + c).dot(x);
}

void CheckFinite(const MatrixF &m, const char *what) {
  for (Eigen::Index t = 0; t < m.rows(); ++t)
    if (!m.row(t).allFinite())
      LK_ERR << what << " coefficients are not finite at frame " << t;
}

}  // namespace

void ComputeLipFrames(const BlendshapeModel &model,
                      const std::vector<int32> &lip_vertices,
                      int32 opening_upper_vertex, int32 opening_lower_vertex,
                      const MatrixF &ref, const MatrixF &pred, LipFrames *out) {
  const int32 ns = model.NumShapes();
  if (ref.cols() != ns || pred.cols() != ns)
    LK_ERR << "expected " << ns << " coefficients a frame (the model's shapes), got "
           << ref.cols() << " (reference) and " << pred.cols() << " (prediction)";
  if (ref.rows() != pred.rows())
    LK_ERR << "the reference has " << ref.rows() << " frames, the prediction " << pred.rows();
  for (int32 v : {opening_upper_vertex, opening_lower_vertex})
    if (v < 0 || v >= model.NumVertices()) LK_ERR << "opening vertex " << v << " out of range";
  CheckFinite(ref, "reference");
  CheckFinite(pred, "predicted");
  std::vector<int32> verts = lip_vertices;
  verts.push_back(opening_upper_vertex);
  verts.push_back(opening_lower_vertex);
  const size_t nl = lip_vertices.size();
  const int32 T = static_cast<int32>(ref.rows());
  out->max_error.resize(T);
  out->opening_ref.resize(T);
  out->opening_pred.resize(T);
  Eigen::MatrixXf vr, vp;
  for (int32 t = 0; t < T; ++t) {
    Eigen::VectorXf xr = ref.row(t).transpose(), xp = pred.row(t).transpose();
    EvaluateVertices(model, verts, xr, &vr);
    EvaluateVertices(model, verts, xp, &vp);
    out->max_error(t) =
        nl > 0 ? (vr.topRows(nl) - vp.topRows(nl)).rowwise().norm().maxCoeff() : 0.0f;
    out->opening_ref(t) = std::max(0.0f, vr(nl, 1) - vr(nl + 1, 1));
    out->opening_pred(t) = std::max(0.0f, vp(nl, 1) - vp(nl + 1, 1));
  }
}

std::vector<int32> ClassifyLipFrames(const std::vector<TimeInterval> &bilabials,
                                     const std::vector<TimeInterval> &pauses,
                                     int32 num_frames, double frame_rate,
                                     double core, double pause_margin,
                                     const std::vector<TimeInterval> &vowels) {
  LK_ASSERT(frame_rate > 0 && core > 0 && core <= 1 && pause_margin >= 0);
  std::vector<int32> cls(num_frames, kLipOther);
  for (const TimeInterval &p : pauses) {
    // The 1e-9 s slack keeps a frame that falls exactly on an end inside.
    double a = p.start + pause_margin - 1e-9, b = p.end - pause_margin + 1e-9;
    for (int32 t = std::max(0, static_cast<int32>(std::ceil(a * frame_rate)));
         t < num_frames && t / frame_rate <= b; ++t)
      if (t / frame_rate >= a) cls[t] = kLipPause;
  }
  auto mark_core = [&](const std::vector<TimeInterval> &segs, int32 c) {
    for (const TimeInterval &p : segs) {
      double half = 0.5 * core * (p.end - p.start), mid = 0.5 * (p.start + p.end);
      double a = mid - half - 1e-9, b = mid + half + 1e-9;
      for (int32 t = std::max(0, static_cast<int32>(std::ceil(a * frame_rate)));
           t < num_frames && t / frame_rate <= b; ++t)
        if (t / frame_rate >= a) cls[t] = c;
    }
  };
  mark_core(vowels, kLipVowel);
  mark_core(bilabials, kLipBilabial);
  return cls;
}

void LipMetricsAccumulator::Add(const LipFrames &f, const std::vector<int32> &frame_class,
                                float closed_mm, float open_mm,
                                const std::vector<bool> &voiced) {
  const Eigen::Index T = f.max_error.size();
  LK_ASSERT(f.opening_ref.size() == T && f.opening_pred.size() == T);
  LK_ASSERT(frame_class.empty() || static_cast<Eigen::Index>(frame_class.size()) == T);
  LK_ASSERT(voiced.empty() || static_cast<Eigen::Index>(voiced.size()) == T);
  for (Eigen::Index t = 0; t < T; ++t) {
    double r = f.opening_ref(t), p = f.opening_pred(t);
    frames += 1;
    sum_max_error += f.max_error(t);
    sum_r += r;
    sum_p += p;
    sum_rr += r * r;
    sum_pp += p * p;
    sum_rp += r * p;
    int32 c = frame_class.empty() ? kLipOther : frame_class[t];
    if (c == kLipBilabial) {
      bilabial_frames += 1;
      bilabial_closed_pred += p < closed_mm;
      bilabial_closed_ref += r < closed_mm;
    } else if (c == kLipPause) {
      pause_frames += 1;
      pause_closed_pred += p < closed_mm;
      pause_closed_ref += r < closed_mm;
    } else if (c == kLipVowel) {
      vowel_frames += 1;
      vowel_open_pred += p >= open_mm;
      vowel_open_ref += r >= open_mm;
    }
    if (!voiced.empty() && voiced[t]) {
      speech_frames += 1;
      speech_open_pred += p >= open_mm;
      speech_open_ref += r >= open_mm;
    }
  }
}

double LipMetricsAccumulator::OpeningCorrelation() const {
  if (frames < 2) return std::numeric_limits<double>::quiet_NaN();
  double vr = sum_rr - sum_r * sum_r / frames, vp = sum_pp - sum_p * sum_p / frames;
  double cov = sum_rp - sum_r * sum_p / frames;
  if (!(vr > 0) || !(vp > 0)) return std::numeric_limits<double>::quiet_NaN();
  return cov / std::sqrt(vr * vp);
}

namespace {
double Ratio(double a, double b) {
  return b > 0 ? a / b : std::numeric_limits<double>::quiet_NaN();
}
}  // namespace

double LipMetricsAccumulator::BilabialClosurePred() const {
  return Ratio(bilabial_closed_pred, bilabial_frames);
}
double LipMetricsAccumulator::BilabialClosureRef() const {
  return Ratio(bilabial_closed_ref, bilabial_frames);
}
double LipMetricsAccumulator::PauseClosurePred() const {
  return Ratio(pause_closed_pred, pause_frames);
}
double LipMetricsAccumulator::PauseClosureRef() const {
  return Ratio(pause_closed_ref, pause_frames);
}
double LipMetricsAccumulator::VowelOpeningPred() const {
  return Ratio(vowel_open_pred, vowel_frames);
}
double LipMetricsAccumulator::VowelOpeningRef() const {
  return Ratio(vowel_open_ref, vowel_frames);
}
double LipMetricsAccumulator::SpeechOpeningPred() const {
  return Ratio(speech_open_pred, speech_frames);
}
double LipMetricsAccumulator::SpeechOpeningRef() const {
  return Ratio(speech_open_ref, speech_frames);
}

}  // namespace lipkit

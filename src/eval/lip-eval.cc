// eval/lip-eval.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "eval/lip-eval.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "base/log.h"
#include "bsc/bsc-rest-gate.h"
#include "util/text-utils.h"

namespace lipkit {

void LipEvalOptions::Register(OptionsItf *opts) {
  metrics.Register(opts);
  opts->Register("frame-rate", &frame_rate,
                 "Frames per second of the BSCs (frame t is the instant t / rate)");
  opts->Register("bilabials", &bilabials, "Comma-separated phones at which the lips close");
  opts->Register("pause-phones", &pause_phones, "Comma-separated phones that are pauses");
  opts->Register("vowels", &vowels, "Comma-separated phones at which the lips are apart");
  opts->Register("bilabial-core", &core,
                 "Middle fraction of a bilabial or vowel phone that is scored");
  opts->Register("pause-margin", &pause_margin, "Seconds at each end of a pause that are not scored");
  opts->Register("min-pause", &min_pause,
                 "Seconds: pauses shorter than this are not scored as pauses");
  opts->Register("length-tolerance", &length_tolerance,
                 "Frame counts may differ by this much (the shorter is scored)");
  opts->Register("ref-all-shapes", &ref_all_shapes,
                 "Evaluate the reference with all its shapes, not only the predicted ones");
}

void LipEvalOptions::Validate() const {
  metrics.Validate();
  if (!(frame_rate >= 1 && frame_rate <= 1000))
    LK_ERR << "--frame-rate must be in [1, 1000], got " << frame_rate;
  if (!(core > 0 && core <= 1)) LK_ERR << "--bilabial-core must be in (0, 1], got " << core;
  if (!(pause_margin >= 0 && pause_margin <= 10))
    LK_ERR << "--pause-margin must be in [0, 10] seconds, got " << pause_margin;
  if (!(min_pause >= 0 && min_pause <= 60))
    LK_ERR << "--min-pause must be in [0, 60] seconds, got " << min_pause;
  if (length_tolerance < 0 || length_tolerance > 1000)
    LK_ERR << "--length-tolerance must be in [0, 1000], got " << length_tolerance;
}

LipEvaluator::LipEvaluator(const LipEvalOptions &opts, const BlendshapeModel &model,
                           const std::string &model_name, const BscNames &ref_names,
                           const BscNames &pred_names)
    : opts_(opts), model_(model), ref_names_(ref_names), pred_names_(pred_names) {
  opts_.Validate();
  // Model columns from each archive's columns; the reference keeps only
  // the predicted shapes unless ref_all_shapes.
  const BscNames model_names(model.Names(), model_name);
  pred_map_ = ColumnMap(pred_names, model_names);
  ref_map_ = ColumnMap(ref_names, model_names);
  for (size_t j = 0; j < pred_map_.size(); ++j) {
    if (pred_map_[j] >= 0) ++num_matched_;
    else if (!opts_.ref_all_shapes) ref_map_[j] = -1;
  }
  if (num_matched_ == 0)
    LK_ERR << "none of the predicted names (" << pred_names.Source()
           << ") is a shape of the model " << model_name;
  for (const std::string &n : pred_names.Names())
    if (model.ShapeIndex(n) < 0)
      LK_WARN << "predicted shape " << n << " is not in the model; it is ignored";
  std::vector<int32> contour = ParseIndexList(opts_.metrics.lip_landmarks, "--lip-landmarks");
  std::vector<int32> opening = ParseIndexList(opts_.metrics.opening_landmarks, "--opening-landmarks");
  for (int32 l : opening)
    if (l >= model.NumLandmarks())
      LK_ERR << "--opening-landmarks: landmark " << l << " out of range, the model "
             << model_name << " has " << model.NumLandmarks();
  lip_verts_ = SelectLipVertices(model, contour, opts_.metrics.lip_depth_mm);
  open_upper_ = model.Landmarks()[opening[0]];
  open_lower_ = model.Landmarks()[opening[1]];
  for (const std::string &p : SplitNameList(opts_.bilabials)) bil_set_.insert(NormalizePhone(p));
  for (const std::string &p : SplitNameList(opts_.pause_phones)) pause_set_.insert(NormalizePhone(p));
  for (const std::string &p : SplitNameList(opts_.vowels)) vowel_set_.insert(NormalizePhone(p));
}

std::vector<TimeInterval> VadPauses(const VectorF &voiced, double frame_rate) {
  std::vector<TimeInterval> out;
  for (const auto &run : UnvoicedRuns(voiced))
    out.push_back({run.first / frame_rate, run.second / frame_rate});
  return out;
}

double LipEvaluator::Add(const MatrixF &ref, const MatrixF &pred,
                         const std::vector<PhoneSegment> *phones, const VectorF *voiced,
                         VectorF *opening_pred) {
  if (pred.cols() != pred_names_.Dim())
    LK_ERR << "the prediction has " << pred.cols() << " columns, " << pred_names_.Source()
           << " names " << pred_names_.Dim();
  if (ref.cols() != ref_names_.Dim())
    LK_ERR << "the reference has " << ref.cols() << " columns, " << ref_names_.Source()
           << " names " << ref_names_.Dim();
  Eigen::Index T = std::min(pred.rows(), ref.rows());
  if (std::abs(pred.rows() - ref.rows()) > opts_.length_tolerance)
    LK_ERR << "the reference has " << ref.rows() << " frames, the prediction " << pred.rows()
           << " (--length-tolerance=" << opts_.length_tolerance << ")";
  if (voiced != nullptr && std::abs(voiced->size() - T) > opts_.length_tolerance)
    LK_ERR << "the voice activity has " << voiced->size() << " frames, the BSCs " << T
           << " (--length-tolerance=" << opts_.length_tolerance << ")";
  MatrixF r, p;
  MapColumns(ref.topRows(T), ref_map_, 0.0f, &r);
  MapColumns(pred.topRows(T), pred_map_, 0.0f, &p);
  LipFrames frames;
  ComputeLipFrames(model_, lip_verts_, open_upper_, open_lower_, r, p, &frames);
  std::vector<TimeInterval> bil, pau, vow;
  if (phones != nullptr) {
    for (const PhoneSegment &s : *phones) {
      if (bil_set_.count(s.phone)) bil.push_back({s.start, s.end});
      if (vowel_set_.count(s.phone)) vow.push_back({s.start, s.end});
      if (voiced == nullptr && pause_set_.count(s.phone)) pau.push_back({s.start, s.end});
    }
  }
  std::vector<bool> speech;
  if (voiced != nullptr) {
    pau = VadPauses(*voiced, opts_.frame_rate);
    speech.assign(T, false);
    for (Eigen::Index t = 0; t < T; ++t)
      speech[t] = (*voiced)(std::min<Eigen::Index>(t, voiced->size() - 1)) > 0.5f;
  }
  std::vector<TimeInterval> long_pauses;
  for (const TimeInterval &i : pau)
    if (i.end - i.start >= opts_.min_pause - 1e-9) long_pauses.push_back(i);
  std::vector<int32> cls;
  if (phones != nullptr || voiced != nullptr)
    cls = ClassifyLipFrames(bil, long_pauses, static_cast<int32>(T), opts_.frame_rate,
                            opts_.core, opts_.pause_margin, vow);
  acc_.Add(frames, cls, opts_.metrics.closed_mm, opts_.metrics.open_mm, speech);
  if (opening_pred != nullptr) *opening_pred = frames.opening_pred;
  return T > 0 ? static_cast<double>(frames.max_error.mean()) : 0.0;
}

namespace {
std::string Fixed(double v, int prec) {
  if (std::isnan(v)) return "nan";
  std::ostringstream os;
  os << std::fixed << std::setprecision(prec) << v;
  return os.str();
}
}  // namespace

void LipEvaluator::WriteSummary(bool with_phones, bool with_vad, std::ostream &os) const {
  os << "lip-vertex-error-mm " << Fixed(acc_.LipVertexError(), 4) << "\n"
     << "mouth-opening-corr " << Fixed(acc_.OpeningCorrelation(), 4) << "\n";
  if (with_phones)
    os << "bilabial-closure-pred " << Fixed(acc_.BilabialClosurePred(), 4) << "\n"
       << "bilabial-closure-ref " << Fixed(acc_.BilabialClosureRef(), 4) << "\n"
       << "bilabial-frames " << acc_.bilabial_frames << "\n"
       << "vowel-opening-pred " << Fixed(acc_.VowelOpeningPred(), 4) << "\n"
       << "vowel-opening-ref " << Fixed(acc_.VowelOpeningRef(), 4) << "\n"
       << "vowel-frames " << acc_.vowel_frames << "\n";
  if (with_phones || with_vad)
    os << "pause-closure-pred " << Fixed(acc_.PauseClosurePred(), 4) << "\n"
       << "pause-closure-ref " << Fixed(acc_.PauseClosureRef(), 4) << "\n"
       << "pause-frames " << acc_.pause_frames << "\n";
  if (with_vad)
    os << "speech-opening-pred " << Fixed(acc_.SpeechOpeningPred(), 4) << "\n"
       << "speech-opening-ref " << Fixed(acc_.SpeechOpeningRef(), 4) << "\n"
       << "speech-frames " << acc_.speech_frames << "\n";
}

}  // namespace lipkit

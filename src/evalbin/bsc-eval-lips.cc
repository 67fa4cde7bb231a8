// evalbin/bsc-eval-lips.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "avsynth/viseme-trajectory.h"
#include "base/log.h"
#include "bsc/bsc-names.h"
#include "face/blendshape-model.h"
#include "face/lip-metrics.h"
#include "matrix/table-types.h"
#include "util/table-types.h"
#include "util/parse-options.h"

namespace lipkit {
namespace {

std::string Fixed(double v, int prec) {
  if (std::isnan(v)) return "nan";
  std::ostringstream os;
  os << std::fixed << std::setprecision(prec) << v;
  return os.str();
}

}  // namespace
}  // namespace lipkit

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Score predicted blendshape coefficients on the lips of a face model:\n"
        "both archives are evaluated on the mesh and compared.  Prints on stdout\n"
        "  lip-vertex-error-mm  mean over frames of the largest distance between\n"
        "                       reference and predicted lip vertices\n"
        "  mouth-opening-corr   Pearson correlation of the mouth openings\n"
        "and, given a phone CTM, the share of frames with closed lips (opening\n"
        "below --closed-mm) in the middle of bilabials (--bilabials) and in\n"
        "pauses (--pause-phones), for the prediction and for the reference.\n"
        "Columns are matched by name; by default only the predicted shapes are\n"
        "taken from the reference (--ref-all-shapes=true keeps all of them), so\n"
        "shapes audio cannot predict (blinks, brows) do not count against it.\n"
        "\n"
        "Usage: bsc-eval-lips [options] <model> <ref-bsc-rspecifier> <pred-bsc-rspecifier> [<phones-ctm>]\n"
        "e.g.: bsc-eval-lips --names=arkit51_names.txt subject.mdl ark:bsc_true.ark ark:bsc_true.ark\n";
    ParseOptions po(usage);
    LipMetricsOptions lip_opts;
    lip_opts.Register(&po);
    std::string names_file, ref_names_file, pred_names_file, per_utt_wspecifier;
    std::string bilabials = "P,B,M", pause_phones = "SIL,SPN";
    double frame_rate = 60.0, core = 0.5, pause_margin = 0.05, max_fail_frac = 0.0;
    int32 length_tolerance = 2;
    bool ref_all_shapes = false;
    po.Register("names", &names_file, "Names file of both archives' columns (or --ref-names and --pred-names)");
    po.Register("ref-names", &ref_names_file, "Names file of the reference's columns");
    po.Register("pred-names", &pred_names_file, "Names file of the prediction's columns");
    po.Register("ref-all-shapes", &ref_all_shapes,
                "Evaluate the reference with all its shapes, not only the predicted ones");
    po.Register("frame-rate", &frame_rate, "Frames per second of the BSCs (frame t is the instant t / rate)");
    po.Register("bilabials", &bilabials, "Comma-separated phones at which the lips close");
    po.Register("pause-phones", &pause_phones, "Comma-separated phones that are pauses");
    po.Register("bilabial-core", &core, "Middle fraction of a bilabial phone that is scored");
    po.Register("pause-margin", &pause_margin, "Seconds at each end of a pause that are not scored");
    po.Register("length-tolerance", &length_tolerance,
                "Frame counts may differ by this much (the shorter is scored)");
    po.Register("max-fail-frac", &max_fail_frac, "Exit 0 if at most this fraction of the keys failed");
    po.Register("per-utt-wspecifier", &per_utt_wspecifier,
                "Table of each utterance's lip vertex error, e.g. ark,t:lve.txt (for compute-mann-whitney)");
    po.Read(argc, argv);
    if (po.NumArgs() != 3 && po.NumArgs() != 4) {
      po.PrintUsage();
      return 1;
    }
    lip_opts.Validate();
    if (!(frame_rate > 0)) LK_ERR << "--frame-rate must be positive";
    if (!(core > 0 && core <= 1)) LK_ERR << "--bilabial-core must be in (0, 1]";
    if (names_file.empty() && (ref_names_file.empty() || pred_names_file.empty()))
      LK_ERR << "give --names, or both --ref-names and --pred-names";
    BscNames ref_names = BscNames::Read(names_file.empty() ? ref_names_file : names_file);
    BscNames pred_names = BscNames::Read(names_file.empty() ? pred_names_file : names_file);
    BlendshapeModel model;
    ReadBlendshapeModel(po.GetArg(1), &model);
    // Model columns from each archive's columns; the reference keeps only
    // the predicted shapes unless --ref-all-shapes.
    const BscNames model_names(model.Names(), po.GetArg(1));
    const std::vector<int32> pred_map = ColumnMap(pred_names, model_names);
    std::vector<int32> ref_map = ColumnMap(ref_names, model_names);
    int32 num_matched = 0;
    for (size_t j = 0; j < pred_map.size(); ++j) {
      if (pred_map[j] >= 0) ++num_matched;
      else if (!ref_all_shapes) ref_map[j] = -1;
    }
    if (num_matched == 0)
      LK_ERR << "none of the predicted names (" << pred_names.Source()
             << ") is a shape of the model " << po.GetArg(1);
    for (const std::string &n : pred_names.Names())
      if (model.ShapeIndex(n) < 0)
        LK_WARN << "predicted shape " << n << " is not in the model; it is ignored";

    std::vector<int32> contour = ParseIndexList(lip_opts.lip_landmarks, "--lip-landmarks");
    std::vector<int32> opening = ParseIndexList(lip_opts.opening_landmarks, "--opening-landmarks");
    for (int32 l : opening)
      if (l >= model.NumLandmarks())
        LK_ERR << "--opening-landmarks: landmark " << l << " out of range, the model has "
               << model.NumLandmarks();
    std::vector<int32> lip_verts = SelectLipVertices(model, contour, lip_opts.lip_depth_mm);
    LK_LOG << "Scoring " << lip_verts.size() << " lip vertices of " << model.NumVertices()
           << "; " << num_matched << " predicted shapes";

    std::map<std::string, std::vector<PhoneSegment>> ctm;
    if (po.NumArgs() == 4) ReadPhoneCtm(po.GetArg(4), &ctm);
    std::set<std::string> bil_set, pause_set;
    for (const std::string &p : SplitNameList(bilabials)) bil_set.insert(NormalizePhone(p));
    for (const std::string &p : SplitNameList(pause_phones)) pause_set.insert(NormalizePhone(p));

    SequentialBaseFloatMatrixReader pred_reader(po.GetArg(3));
    RandomAccessBaseFloatMatrixReader ref_reader(po.GetArg(2));
    DoubleWriter per_utt;
    if (!per_utt_wspecifier.empty() && !per_utt.Open(per_utt_wspecifier))
      LK_ERR << "cannot open " << per_utt_wspecifier;
    LipMetricsAccumulator acc;
    int64 num_done = 0, num_fail = 0;
    for (; !pred_reader.Done(); pred_reader.Next()) {
      const std::string key = pred_reader.Key();
      try {
        if (!ref_reader.HasKey(key)) LK_ERR << "no reference";
        const MatrixF &pred = pred_reader.Value(), &ref = ref_reader.Value(key);
        if (pred.cols() != pred_names.Dim())
          LK_ERR << "the prediction has " << pred.cols() << " columns, " << pred_names.Source()
                 << " names " << pred_names.Dim();
        if (ref.cols() != ref_names.Dim())
          LK_ERR << "the reference has " << ref.cols() << " columns, " << ref_names.Source()
                 << " names " << ref_names.Dim();
        Eigen::Index T = std::min(pred.rows(), ref.rows());
        if (std::abs(pred.rows() - ref.rows()) > length_tolerance)
          LK_ERR << "the reference has " << ref.rows() << " frames, the prediction " << pred.rows()
                 << " (--length-tolerance=" << length_tolerance << ")";
        MatrixF r, p;
        MapColumns(ref.topRows(T), ref_map, 0.0f, &r);
        MapColumns(pred.topRows(T), pred_map, 0.0f, &p);
        LipFrames frames;
        ComputeLipFrames(model, lip_verts, model.Landmarks()[opening[0]],
                         model.Landmarks()[opening[1]], r, p, &frames);
        std::vector<int32> cls;
        if (po.NumArgs() == 4) {
          auto it = ctm.find(key);
          if (it == ctm.end()) LK_ERR << "no phones in " << po.GetArg(4);
          std::vector<TimeInterval> bil, pau;
          for (const PhoneSegment &s : it->second) {
            if (bil_set.count(s.phone)) bil.push_back({s.start, s.end});
            if (pause_set.count(s.phone)) pau.push_back({s.start, s.end});
          }
          cls = ClassifyLipFrames(bil, pau, static_cast<int32>(T), frame_rate, core, pause_margin);
        }
        if (GetVerboseLevel() >= 2) {
          for (Eigen::Index t = 0; t < T; ++t) {
            LK_VLOG(2) << key << " frame " << t << " class " << (cls.empty() ? 0 : cls[t])
                       << " opening ref " << frames.opening_ref(t) << " pred "
                       << frames.opening_pred(t) << " max lip error " << frames.max_error(t);
          }
        }
        acc.Add(frames, cls, lip_opts.closed_mm);
        if (per_utt.IsOpen()) per_utt.Write(key, static_cast<double>(frames.max_error.mean()));
        ++num_done;
      } catch (const Error &e) {
        LK_WARN << "utterance " << key << ": " << e.message();
        ++num_fail;
      }
    }
    std::cout << "lip-vertex-error-mm " << Fixed(acc.LipVertexError(), 4) << "\n"
              << "mouth-opening-corr " << Fixed(acc.OpeningCorrelation(), 4) << "\n";
    if (po.NumArgs() == 4)
      std::cout << "bilabial-closure-pred " << Fixed(acc.BilabialClosurePred(), 4) << "\n"
                << "bilabial-closure-ref " << Fixed(acc.BilabialClosureRef(), 4) << "\n"
                << "bilabial-frames " << acc.bilabial_frames << "\n"
                << "pause-closure-pred " << Fixed(acc.PauseClosurePred(), 4) << "\n"
                << "pause-closure-ref " << Fixed(acc.PauseClosureRef(), 4) << "\n"
                << "pause-frames " << acc.pause_frames << "\n";
    LK_LOG << "Scored " << num_done << " utterances (" << acc.frames << " frames), " << num_fail
           << " failed";
    int64 total = num_done + num_fail;
    bool ok = num_done > 0 && num_fail <= max_fail_frac * total;
    if (per_utt.IsOpen()) ok = per_utt.Close() && ok;
    return ok ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}

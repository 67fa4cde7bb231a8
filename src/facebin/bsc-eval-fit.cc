// facebin/bsc-eval-fit.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>
#include <vector>

#include "base/log.h"
#include "face/rgbd-fit.h"
#include "matrix/table-types.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Compare fitted BSCs (and head poses) with ground truth.  Prints, on stdout,\n"
        "\"bsc-mae <mean absolute error over all coefficients and frames>\" and,\n"
        "given poses, \"rotation-deg <mean angle>\" and \"translation-mm <mean\n"
        "distance>\".  With --offset-free, also \"rotation-deg-offset-free\" and\n"
        "\"translation-mm-offset-free\": the same after taking out one constant rigid\n"
        "offset of the model's frame (the data fix a personalised face only up to\n"
        "one; every fitted pose then carries it).  Give one subject's utterances.\n"
        "\n"
        "Usage: bsc-eval-fit [options] <true-bsc-rspecifier> <est-bsc-rspecifier> "
        "[<true-pose-rspecifier> <est-pose-rspecifier>]\n"
        "e.g.: bsc-eval-fit ark:bsc_true.ark ark:bsc_true.ark\n";
    ParseOptions po(usage);
    bool offset_free = false;
    po.Register("offset-free", &offset_free,
                "Also print the pose errors up to one constant offset of the model's frame");
    po.Read(argc, argv);
    if (po.NumArgs() != 2 && po.NumArgs() != 4) {
      po.PrintUsage();
      return 1;
    }
    const bool poses = po.NumArgs() == 4;
    SequentialBaseFloatMatrixReader truth(po.GetArg(1));
    RandomAccessBaseFloatMatrixReader est(po.GetArg(2));
    RandomAccessBaseFloatMatrixReader pose_true, pose_est;
    if (poses && (!pose_true.Open(po.GetArg(3)) || !pose_est.Open(po.GetArg(4))))
      LK_ERR << "could not open the pose tables";
    FitErrors err;
    std::vector<MatrixF> all_true, all_est;
    int64 num_done = 0, num_fail = 0;
    for (; !truth.Done(); truth.Next()) {
      const std::string key = truth.Key();
      if (!est.HasKey(key) || (poses && (!pose_true.HasKey(key) || !pose_est.HasKey(key)))) {
        LK_WARN << "utterance " << key << ": no estimate (or pose) to compare";
        ++num_fail;
        continue;
      }
      try {
        MatrixF empty;
        AccumulateFitErrors(truth.Value(), est.Value(key), poses ? pose_true.Value(key) : empty,
                            poses ? pose_est.Value(key) : empty, &err);
        if (poses && offset_free) {
          all_true.push_back(pose_true.Value(key));
          all_est.push_back(pose_est.Value(key));
        }
      } catch (const Error &e) {
        LK_WARN << "utterance " << key << ": " << e.message();
        ++num_fail;
        continue;
      }
      ++num_done;
    }
    std::cout << "bsc-mae " << err.Mae() << "\n";
    if (poses)
      std::cout << "rotation-deg " << err.RotationDeg() << "\ntranslation-mm "
                << err.TranslationMm() << "\n";
    if (poses && offset_free) {
      double r, t;
      OffsetFreePoseErrors(all_true, all_est, &r, &t);
      std::cout << "rotation-deg-offset-free " << r << "\ntranslation-mm-offset-free " << t << "\n";
    }
    LK_LOG << "Compared " << num_done << " utterances (" << err.frames << " frames), "
           << num_fail << " without estimates";
    return (num_done > 0 && num_fail == 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}

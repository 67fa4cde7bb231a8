// bscbin/compute-bsc-error.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "bsc/bsc-error.h"
#include "bsc/bsc-names.h"
#include "matrix/table-types.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Mean absolute error between reference and predicted blendshape\n"
        "coefficients, per coefficient and overall (averaged over all frames\n"
        "of all utterances), as in the paper's Table 2.  Columns are matched\n"
        "by name, so 32 predicted shapes can be scored against 51-shape\n"
        "ground truth; --subset limits the score to some names.  Keys are\n"
        "those of the prediction archive; one missing from the reference is\n"
        "warned about and counted.  Prints the table to stdout; with\n"
        "--per-utt-wspecifier also writes each utterance's MAE (e.g. for\n"
        "compute-mann-whitney --column=2 on two systems' files).\n"
        "\n"
        "Usage: compute-bsc-error [options] <ref-bsc-rspecifier> "
        "<pred-bsc-rspecifier>\n"
        "e.g.: compute-bsc-error --ref-names=conf/bsc_names_51.txt "
        "--pred-names=conf/bsc_names_speech32.txt --max-fail-frac=0.5 "
        "ark:tests/data/bsc/ref51.txt ark:tests/data/bsc/pred32.txt\n";
    ParseOptions po(usage);
    std::string names_file, ref_names_file, pred_names_file, subset_file,
        subset_list;
    int32 length_tolerance = 0;
    float max_fail_frac = 0.0f;
    std::string per_utt_wspecifier;
    po.Register("names", &names_file,
                "Names file of both archives' columns (or give --ref-names "
                "and --pred-names)");
    po.Register("ref-names", &ref_names_file, "Names file of the reference");
    po.Register("pred-names", &pred_names_file, "Names file of the prediction");
    po.Register("subset", &subset_file,
                "Names file of the coefficients to score, e.g. "
                "conf/bsc_names_speech32.txt (default: every predicted name)");
    po.Register("subset-names", &subset_list,
                "Comma-separated names to score (instead of --subset)");
    po.Register("length-tolerance", &length_tolerance,
                "Frame counts may differ by this much (the shorter is scored)");
    po.Register("max-fail-frac", &max_fail_frac,
                "Exit 0 if at most this fraction of the keys failed");
    po.Register("per-utt-wspecifier", &per_utt_wspecifier,
                "Table to write each utterance's MAE to, e.g. ark,t:mae.txt");
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    if (ref_names_file.empty()) ref_names_file = names_file;
    if (pred_names_file.empty()) pred_names_file = names_file;
    if (ref_names_file.empty() || pred_names_file.empty())
      LK_ERR << "give --names, or both --ref-names and --pred-names";
    if (!subset_file.empty() && !subset_list.empty())
      LK_ERR << "give --subset or --subset-names, not both";
    if (length_tolerance < 0) LK_ERR << "--length-tolerance must be >= 0";
    BscNames ref_names = BscNames::Read(ref_names_file);
    BscNames pred_names = BscNames::Read(pred_names_file);
    std::vector<std::string> subset = subset_file.empty()
                                          ? SplitNameList(subset_list)
                                          : BscNames::Read(subset_file).Names();
    BscErrorAccumulator acc(ref_names, pred_names, subset);

    RandomAccessBaseFloatMatrixReader ref_reader(po.GetArg(1));
    SequentialBaseFloatMatrixReader pred_reader(po.GetArg(2));
    DoubleWriter per_utt_writer;
    if (!per_utt_wspecifier.empty() && !per_utt_writer.Open(per_utt_wspecifier))
      LK_ERR << "cannot open --per-utt-wspecifier=" << per_utt_wspecifier;
    int64 num_done = 0, num_missing = 0, num_fail = 0;
    for (; !pred_reader.Done(); pred_reader.Next()) {
      const std::string &key = pred_reader.Key();
      if (!ref_reader.HasKey(key)) {
        LK_WARN << "Key '" << key << "' is not in the reference "
                << po.GetArg(1);
        ++num_missing;
        continue;
      }
      double utt_mae = 0.0;
      try {
        acc.Accumulate(ref_reader.Value(key), pred_reader.Value(),
                       length_tolerance, &utt_mae);
      } catch (const Error &e) {
        LK_WARN << "Key '" << key << "': " << e.what();
        ++num_fail;
        continue;
      }
      if (per_utt_writer.IsOpen()) per_utt_writer.Write(key, utt_mae);
      ++num_done;
    }
    bool ok = pred_reader.Close();
    ok = ref_reader.Close() && ok;
    if (per_utt_writer.IsOpen()) ok = per_utt_writer.Close() && ok;
    if (num_done == 0) LK_ERR << "No utterance scored";
    acc.PrintTable(std::cout);
    std::cout.flush();
    int64 num_keys = num_done + num_missing + num_fail;
    LK_LOG << "Scored " << num_done << " utterances (" << acc.NumFrames()
           << " frames, " << acc.NumScored() << " coefficients); "
           << num_missing << " missing from the reference, " << num_fail
           << " failed; MAE " << acc.OverallMae();
    bool fail_ok = num_missing + num_fail <= max_fail_frac * num_keys;
    return (ok && fail_ok) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}

// hmmbin/convert-ali.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "hmm/alignment-utils.h"
#include "util/parse-options.h"
#include "util/table-types.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Convert alignments from one model to another (e.g. monophone to\n"
        "triphone) with the same topology: the same phones, the same frames\n"
        "per HMM state and transition; each state takes the pdf the new tree\n"
        "gives it in its phone context along the alignment.\n"
        "\n"
        "Usage: convert-ali [options] <old-model> <new-model> <new-tree> "
        "<old-alignments-rspecifier> <new-alignments-wspecifier>\n"
        "e.g.: convert-ali 1.mdl tri/0.mdl tri/tree ark:ali_1.ark ark,t:-\n";
    ParseOptions po(usage);
    float max_fail_frac = 0.0f;
    po.Register("max-fail-frac", &max_fail_frac,
                "Exit with success if at most this fraction of alignments "
                "failed to convert");
    po.Read(argc, argv);
    if (po.NumArgs() != 5) {
      po.PrintUsage();
      return 1;
    }
    if (!(max_fail_frac >= 0.0f && max_fail_frac <= 1.0f))
      LK_ERR << "--max-fail-frac must be in [0, 1], got " << max_fail_frac;
    TransitionModel old_tm, new_tm;
    ReadTransitionModel(po.GetArg(1), &old_tm);
    ReadTransitionModel(po.GetArg(2), &new_tm);
    ContextDependency new_tree;
    ReadContextDependency(po.GetArg(3), &new_tree);
    std::string why;
    if (!SameTopologyStructure(old_tm.GetTopo(), new_tm.GetTopo(), &why))
      LK_ERR << "The topologies of " << po.GetArg(1) << " and " << po.GetArg(2)
             << " differ (" << why << "); alignments cannot be converted";
    if (new_tree.NumPdfs() != new_tm.NumPdfs())
      LK_ERR << "The tree " << po.GetArg(3) << " has " << new_tree.NumPdfs()
             << " pdfs, the model " << po.GetArg(2) << " " << new_tm.NumPdfs();
    SequentialInt32VectorReader reader(po.GetArg(4));
    Int32VectorWriter writer(po.GetArg(5));
    int64 num_done = 0, num_err = 0, frames = 0;
    for (; !reader.Done(); reader.Next()) {
      const std::string &key = reader.Key();
      std::vector<int32> new_ali;
      std::string error;
      if (!ConvertAlignment(old_tm, new_tm, new_tree, reader.Value(), &new_ali,
                            &error)) {
        LK_WARN << "Could not convert the alignment of " << key << ": "
                << error;
        ++num_err;
        continue;
      }
      writer.Write(key, new_ali);
      frames += static_cast<int64>(new_ali.size());
      ++num_done;
    }
    bool ok = reader.Close();
    ok = writer.Close() && ok;
    LK_LOG << "Succeeded converting alignments for " << num_done
           << " utterances (" << frames << " frames), failed for " << num_err;
    bool within = num_err <= max_fail_frac * (num_done + num_err);
    return (ok && num_done > 0 && within) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}

// bscbin/bsc-retarget.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "bsc/bsc-names.h"
#include "bsc/bsc-retarget.h"
#include "matrix/table-types.h"
#include "util/kaldi-io.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Drive any rig from BSCs by a linear map: each line of --map is a\n"
        "control of the target rig and the weighted sum of input shapes it\n"
        "is, '<target> <source>=<weight> ...' (negative weights subtract);\n"
        "a line with no sources copies the input column of the same name.\n"
        "Output columns are the map's targets in its order, clamped to\n"
        "[--clamp-min, --clamp-max] unless --clamp=false.  Source names must\n"
        "be among --names.  --target-names-out writes the output's names\n"
        "(for bsc-export --names).\n"
        "\n"
        "Usage: bsc-retarget [options] --names=<names-file> --map=<map-file> "
        "<bsc-rspecifier> <out-wspecifier>\n"
        "e.g.: bsc-retarget --names=conf/bsc_names_speech32.txt "
        "--map=conf/retarget_jaw_lips.txt ark:tests/data/bsc/pred32.txt "
        "ark,t:-\n";
    ParseOptions po(usage);
    std::string names_file, map_file, names_out;
    RetargetOptions opts;
    po.Register("names", &names_file,
                "Names file of the input columns (required)");
    po.Register("map", &map_file,
                "Retargeting map, one target control a line (required)");
    po.Register("target-names-out", &names_out,
                "If set, write the output column names (the map's targets) "
                "here, one a line");
    opts.Register(&po);
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    if (names_file.empty() || map_file.empty())
      LK_ERR << "--names and --map are required";
    if (opts.clamp) opts.Validate();
    BscNames names = BscNames::Read(names_file);
    RetargetMap map = RetargetMap::Read(map_file);
    MatrixD matrix = map.Matrix(names);
    if (!names_out.empty()) {
      std::string text;
      for (const std::string &n : map.TargetNames().Names()) text += n + "\n";
      WriteFileAtomic(names_out, text);
    }
    SequentialBaseFloatMatrixReader reader(po.GetArg(1));
    BaseFloatMatrixWriter writer(po.GetArg(2));
    int64 num_done = 0, num_fail = 0, num_frames = 0, num_values = 0,
          num_clamped = 0;
    MatrixF out;
    for (; !reader.Done(); reader.Next()) {
      const std::string &key = reader.Key();
      const MatrixF &in = reader.Value();
      if (in.cols() != names.Dim()) {
        LK_WARN << "Key '" << key << "': " << in.cols() << " columns, but "
                << names_file << " has " << names.Dim() << " names";
        ++num_fail;
        continue;
      }
      int64 clamped = 0;
      try {
        Retarget(matrix, opts, names, in, &out, &clamped);
      } catch (const Error &e) {
        LK_WARN << "Key '" << key << "': " << e.message();
        ++num_fail;
        continue;
      }
      writer.Write(key, out);
      num_clamped += clamped;
      num_values += out.size();
      num_frames += out.rows();
      ++num_done;
    }
    bool ok = reader.Close();
    ok = writer.Close() && ok;
    LK_LOG << "Retargeted " << num_done << " utterances (" << num_frames
           << " frames) from " << names.Dim()
           << " shapes to " << map.NumTargets() << " controls ("
           << map.NumIdentity() << " copied), " << num_fail << " failed; "
           << num_clamped << " of " << num_values << " values clamped";
    return (ok && num_done > 0 && num_fail == 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}

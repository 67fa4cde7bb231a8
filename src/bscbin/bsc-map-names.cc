// bscbin/bsc-map-names.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "bsc/bsc-names.h"
#include "matrix/table-types.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Rearrange the columns of BSC matrices from one names file to another:\n"
        "column j of the output is the input column named --to-names' j-th\n"
        "name, or --fill where the input has no such name (e.g. the 32\n"
        "predicted speech shapes into the 51 columns of a face model for\n"
        "bsc-render).  Input names the output lacks are dropped (logged once).\n"
        "\n"
        "Usage: bsc-map-names [options] --from-names=<names> --to-names=<names> "
        "<bsc-rspecifier> <bsc-wspecifier>\n"
        "e.g.: bsc-map-names --from-names=conf/bsc_names_speech32.txt "
        "--to-names=conf/bsc_names_51.txt ark:tests/data/bsc/pred32.txt ark,t:-\n";
    ParseOptions po(usage);
    std::string from_file, to_file;
    float fill = 0.0f;
    po.Register("from-names", &from_file, "Names file of the input columns (required)");
    po.Register("to-names", &to_file, "Names file of the output columns (required)");
    po.Register("fill", &fill, "Value of output columns the input does not have");
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    if (from_file.empty() || to_file.empty()) LK_ERR << "--from-names and --to-names are required";
    BscNames from = BscNames::Read(from_file), to = BscNames::Read(to_file);
    std::vector<int32> map = ColumnMap(from, to);
    int32 found = 0;
    for (int32 c : map) found += c >= 0;
    if (found == 0)
      LK_ERR << "no name of " << from_file << " is in " << to_file << ": nothing to copy";
    std::string dropped;
    for (const std::string &n : from.Names())
      if (to.Index(n) < 0) dropped += (dropped.empty() ? "" : ",") + n;
    if (!dropped.empty()) LK_LOG << "Input columns not in " << to_file << " are dropped: " << dropped;
    SequentialBaseFloatMatrixReader reader(po.GetArg(1));
    BaseFloatMatrixWriter writer(po.GetArg(2));
    int64 num_done = 0, num_fail = 0;
    MatrixF out;
    for (; !reader.Done(); reader.Next()) {
      const std::string &key = reader.Key();
      const MatrixF &in = reader.Value();
      if (in.cols() != from.Dim()) {
        LK_WARN << "Key '" << key << "': " << in.cols() << " columns, but " << from_file
                << " has " << from.Dim() << " names";
        ++num_fail;
        continue;
      }
      MapColumns(in, map, fill, &out);
      writer.Write(key, out);
      ++num_done;
    }
    bool ok = reader.Close();
    ok = writer.Close() && ok;
    LK_LOG << "Mapped " << num_done << " utterances from " << from.Dim() << " to " << to.Dim()
           << " columns (" << found << " copied), " << num_fail << " failed.";
    return (ok && num_done > 0 && num_fail == 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}

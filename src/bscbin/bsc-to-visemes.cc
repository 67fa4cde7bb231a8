// bscbin/bsc-to-visemes.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <cmath>
#include <iostream>

#include "base/log.h"
#include "bsc/bsc-names.h"
#include "bsc/bsc-visemes.h"
#include "matrix/table-types.h"
#include "util/kaldi-io.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Turn ARKit blendshape coefficients into per-frame viseme weights\n"
        "(by default the 15 Oculus/Meta visemes sil PP FF TH DD kk CH SS nn\n"
        "RR aa E I O U, conf/viseme_names.txt): each frame is the\n"
        "non-negative mix of the visemes' ARKit poses (--table, one viseme a\n"
        "line, '<viseme> <shape>=<weight> ...') that fits its values best in\n"
        "least squares, with weights >= 0 that sum to 1 (NNLS, the sum by a\n"
        "heavily weighted extra row, then normalised).  sil, the neutral face,\n"
        "takes the weight the others leave.  Input shapes no viseme uses\n"
        "are ignored; shapes of the table the input lacks count as 0 (with a\n"
        "warning).  Output columns are the table's visemes in its order.\n"
        "\n"
        "Usage: bsc-to-visemes [options] --names=<names-file> "
        "<bsc-rspecifier> <viseme-wspecifier>\n"
        "e.g.: bsc-to-visemes --names=conf/bsc_names_51.txt "
        "ark:tests/data/bsc/ref51.txt ark,t:-\n";
    ParseOptions po(usage);
    std::string names_file, table_file = "conf/visemes_arkit.txt",
                names_out;
    VisemeSolverOptions opts;
    po.Register("names", &names_file,
                "Names file of the input columns (required)");
    po.Register("table", &table_file,
                "Viseme table: each viseme's ARKit pose (the default is relative "
                "to the current directory, the top of the tree)");
    po.Register("viseme-names-out", &names_out,
                "If set, write the output column names (the table's visemes) "
                "here, one a line, for bsc-export --names");
    opts.Register(&po);
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    if (names_file.empty()) LK_ERR << "--names is required";
    opts.Validate();
    BscNames names = BscNames::Read(names_file);
    VisemeTable table = VisemeTable::Read(table_file);
    VisemeSolver solver(table, names, opts);
    std::vector<std::string> mixes;
    table.MixedVisemes(&mixes);
    for (const std::string &m : mixes)
      LK_WARN << "In " << table.Source() << ", a viseme's pose is a mix of "
              << "others' (" << m << "): frames of that pose show the mix";
    if (!solver.MissingShapes().empty()) {
      std::string list;
      for (const std::string &s : solver.MissingShapes())
        list += (list.empty() ? "" : ",") + s;
      LK_WARN << "Shapes of " << table.Source() << " that " << names_file
              << " lacks count as 0: " << list;
    }
    if (solver.NumUsedShapes() == 0)
      LK_ERR << "no shape of " << table.Source() << " is in " << names_file
             << ": nothing to fit";
    if (!solver.IgnoredShapes().empty()) {
      std::string list;
      for (const std::string &s : solver.IgnoredShapes())
        list += (list.empty() ? "" : ",") + s;
      LK_LOG << "Input shapes no viseme uses are ignored: " << list;
    }
    if (!names_out.empty()) {
      std::string text;
      for (const std::string &n : table.Names().Names()) text += n + "\n";
      WriteFileAtomic(names_out, text);
    }
    SequentialBaseFloatMatrixReader reader(po.GetArg(1));
    BaseFloatMatrixWriter writer(po.GetArg(2));
    int64 num_done = 0, num_fail = 0, num_frames = 0;
    double sum_sq = 0;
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
      double utt_sq = 0;
      try {
        solver.Solve(in, &out, &utt_sq);
      } catch (const Error &e) {
        LK_WARN << "Key '" << key << "': " << e.message();
        ++num_fail;
        continue;
      }
      writer.Write(key, out);
      sum_sq += utt_sq;
      num_frames += in.rows();
      ++num_done;
    }
    bool ok = reader.Close();
    ok = writer.Close() && ok;
    double rms = num_frames > 0 ? std::sqrt(sum_sq / num_frames) : 0.0;
    LK_LOG << "Converted " << num_done << " utterances (" << num_frames
           << " frames) from " << names.Dim() << " shapes ("
           << solver.NumUsedShapes() << " in the fit) to "
           << solver.NumVisemes() << " visemes, " << num_fail
           << " failed; pose fit residual RMS " << rms;
    return (ok && num_done > 0 && num_fail == 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}

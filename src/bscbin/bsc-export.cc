// bscbin/bsc-export.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include "base/log.h"
#include "bsc/bsc-formats.h"
#include "bsc/bsc-names.h"
#include "matrix/table-types.h"
#include "util/kaldi-io.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Write blendshape coefficients in formats animation tools read, one\n"
        "file per utterance, <output-dir>/<key>.csv or .json:\n"
        "  livelink  CSV in the layout of the Live Link Face app (Timecode,\n"
        "            BlendShapeCount, the 52 ARKit shapes, 9 head and eye\n"
        "            rotations; shapes not in --names and rotations are 0)\n"
        "  csv       frame,time,<names> and one line per frame\n"
        "  json      {key, frame_rate, num_frames, duration, names, frames}\n"
        "With '-' as output everything goes to stdout (json: one object a\n"
        "line; csv and livelink: a single utterance).  glTF (.glb) export\n"
        "needs the face mesh and is not done here.\n"
        "\n"
        "Usage: bsc-export [options] --names=<names-file> <bsc-rspecifier> "
        "<output-dir>|-\n"
        "e.g.: bsc-export --format=livelink --names=conf/bsc_names_51.txt "
        "ark:tests/data/bsc/ref51.txt /tmp\n";
    ParseOptions po(usage);
    std::string names_file, format = "livelink";
    double frame_rate = 60.0, timecode_rate = 0.0, start_time = 0.0;
    po.Register("names", &names_file, "Names file of the columns (required)");
    po.Register("format", &format, "Output format: livelink, csv or json");
    po.Register("frame-rate", &frame_rate, "Frames per second of the BSCs");
    po.Register("timecode-rate", &timecode_rate,
                "Rate at which livelink timecodes count frames (0: "
                "--frame-rate rounded up)");
    po.Register("start-time", &start_time,
                "Time in seconds of the first frame (livelink timecodes)");
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    if (names_file.empty()) LK_ERR << "--names is required";
    if (format != "livelink" && format != "csv" && format != "json")
      LK_ERR << "--format must be livelink, csv or json, got '" << format
             << "'";
    if (!(frame_rate > 0) || timecode_rate < 0 || start_time < 0)
      LK_ERR
          << "--frame-rate must be > 0, --timecode-rate and --start-time >= 0";
    if (timecode_rate == 0) timecode_rate = std::ceil(frame_rate - 1e-9);
    BscNames names = BscNames::Read(names_file);
    const std::string out_dir = po.GetArg(2);
    const bool to_stdout = (out_dir == "-");
    const std::string ext = format == "json" ? ".json" : ".csv";
    std::unique_ptr<Output> stdout_output;
    if (to_stdout) stdout_output.reset(new Output("-", false, false));
    SequentialBaseFloatMatrixReader reader(po.GetArg(1));
    int64 num_done = 0, num_fail = 0;
    for (; !reader.Done(); reader.Next()) {
      const std::string &key = reader.Key();
      const MatrixF &bsc = reader.Value();
      std::ostringstream os;
      try {
        if (to_stdout && format != "json" && num_done > 0)
          LK_ERR << "output '-' takes one utterance in --format=" << format
                 << "; give an output directory";
        if (bsc.cols() != names.Dim())
          LK_ERR << bsc.cols() << " columns, but " << names_file << " has "
                 << names.Dim() << " names";
        for (int64 i = 0; i < bsc.size(); ++i)
          if (!std::isfinite(bsc.data()[i]))
            LK_ERR << "non-finite value at frame " << i / bsc.cols();
        if (format == "livelink")
          WriteLiveLinkCsv(bsc, names, frame_rate, timecode_rate, start_time,
                           os);
        else if (format == "csv")
          WriteBscCsv(bsc, names, frame_rate, os);
        else
          WriteBscJson(key, bsc, names, frame_rate, os);
      } catch (const Error &e) {
        LK_WARN << "Key '" << key << "': " << e.what();
        ++num_fail;
        continue;
      }
      if (to_stdout) {
        stdout_output->Stream() << os.str();
      } else {
        if (key.find('/') != std::string::npos)
          LK_ERR << "Key '" << key << "' holds '/', cannot be a file name";
        WriteFileAtomic(out_dir + "/" + key + ext, os.str());
      }
      ++num_done;
    }
    bool ok = reader.Close();
    if (stdout_output) ok = stdout_output->Close() && ok;
    LK_LOG << "Exported " << num_done << " utterances as " << format << ", "
           << num_fail << " failed.";
    return (ok && num_done > 0 && num_fail == 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}

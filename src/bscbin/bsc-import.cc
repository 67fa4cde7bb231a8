// bscbin/bsc-import.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>
#include <sstream>

#include "base/log.h"
#include "bsc/bsc-formats.h"
#include "bsc/bsc-names.h"
#include "matrix/table-types.h"
#include "util/kaldi-io.h"
#include "util/parse-options.h"
#include "util/text-utils.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Read Live Link Face CSV takes (from the iPhone app) into a BSC\n"
        "archive: the columns named in --names (matched without regard to\n"
        "case), resampled by linear interpolation to --frame-rate at the\n"
        "times first-timecode + k / frame-rate.  Timecodes HH:MM:SS:FF.fff\n"
        "count frames at --timecode-rate: the rate of the timecode's frame\n"
        "field, which the app counts at 60 for takes recorded at 30 fps too\n"
        "(check that FF goes past 29).  Lines where the app lost the face\n"
        "('<timecode>,0') are left out and the gap filled (--lost-rows); they\n"
        "are counted in the log.  The\n"
        "list has lines '<key> <csv-rxfilename>', as a wav.scp.  Unknown\n"
        "column names, wrong field counts, non-increasing timecodes and\n"
        "values that are not finite numbers are errors naming file and line.\n"
        "\n"
        "Usage: bsc-import [options] --names=<names-file> <csv-list> "
        "<bsc-wspecifier>\n"
        "e.g.: echo take tests/data/bsc/take30.csv | bsc-import "
        "--timecode-rate=30 --names=conf/bsc_names_51.txt - ark,t:-\n";
    ParseOptions po(usage);
    std::string names_file;
    double frame_rate = 60.0, timecode_rate = 60.0;
    std::string lost_rows = "interpolate";
    po.Register("names", &names_file,
                "Names file of the output columns (required)");
    po.Register("frame-rate", &frame_rate, "Frame rate of the output BSCs");
    po.Register("timecode-rate", &timecode_rate,
                "Frames per second that the timecodes' frame field counts (the "
                "app counts 60 a second also for takes recorded at 30 fps)");
    po.Register("lost-rows", &lost_rows,
                "Lines where tracking was lost: 'interpolate' across the gap or "
                "'hold' the last tracked values (at the take's ends the nearest "
                "tracked values are held either way)");
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    if (names_file.empty()) LK_ERR << "--names is required";
    if (!(frame_rate > 0 && frame_rate <= 10000) || !(timecode_rate > 0 && timecode_rate <= 10000))
      LK_ERR << "--frame-rate and --timecode-rate must be in (0, 10000]";
    if (lost_rows != "interpolate" && lost_rows != "hold")
      LK_ERR << "--lost-rows must be interpolate or hold, got '" << lost_rows << "'";
    const LostRowFill fill = lost_rows == "hold" ? LostRowFill::kHold : LostRowFill::kInterpolate;
    int64 num_lost_total = 0;
    BscNames names = BscNames::Read(names_file);
    std::string list = ReadWholeFile(po.GetArg(1));
    BaseFloatMatrixWriter writer(po.GetArg(2));
    std::istringstream ls(list);
    std::string line, key, csv;
    int64 line_no = 0, num_done = 0, num_fail = 0;
    while (std::getline(ls, line)) {
      ++line_no;
      Trim(&line);
      if (line.empty()) continue;
      SplitFirstToken(line, &key, &csv);
      if (!IsToken(key) || csv.empty())
        LK_ERR << PrintableRxfilename(po.GetArg(1)) << ":" << line_no
               << ": expected '<key> <csv-rxfilename>', got '" << line << "'";
      MatrixF bsc;
      try {
        Input input(csv);
        LiveLinkTake take;
        ReadLiveLinkCsv(input.Stream(), csv, timecode_rate, &take);
        if (!take.lost_times.empty()) {
          LK_LOG << key << ": tracking was lost on " << take.lost_times.size() << " of "
                 << take.lost_times.size() + take.times.size() << " lines of " << csv
                 << "; " << (fill == LostRowFill::kHold ? "held" : "interpolated");
          num_lost_total += static_cast<int64>(take.lost_times.size());
        }
        FillLostLiveLinkRows(fill, &take);
        LiveLinkTakeToBsc(take, names, frame_rate, csv, &bsc);
        if (input.Close() != 0) LK_ERR << "command failed: " << csv;
        LK_VLOG(1) << key << ": " << take.values.rows() << " lines, "
                   << take.times.back() - take.times.front() << " s, "
                   << bsc.rows() << " frames";
      } catch (const Error &e) {
        LK_WARN << "Key '" << key << "': " << e.message();
        ++num_fail;
        continue;
      }
      writer.Write(key, bsc);
      ++num_done;
    }
    bool ok = writer.Close();
    LK_LOG << "Imported " << num_done << " takes, " << num_fail << " failed; "
           << num_lost_total << " lines had lost tracking.";
    return (ok && num_done > 0 && num_fail == 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}

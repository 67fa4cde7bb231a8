// bscbin/bsc-to-mouth-shapes.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <cmath>
#include <iostream>
#include <sstream>

#include "base/log.h"
#include "bsc/bsc-mouth-shapes.h"
#include "bsc/bsc-names.h"
#include "matrix/table-types.h"
#include "util/file-utils.h"
#include "util/kaldi-io.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Turn ARKit blendshape coefficients into the mouth shapes of 2D\n"
        "animation, in Rhubarb Lip Sync's letters and file formats: basic\n"
        "shapes A (closed: M B P), B (slightly open, clenched teeth: most\n"
        "consonants, EE), C (open: EH AE), D (wide open: AA), E (slightly\n"
        "rounded: AO ER), F (puckered: UW OW W), and the extended G (upper\n"
        "teeth on the lower lip: F V), H (long L) and X (at rest), of which\n"
        "--extended-shapes picks those the character has (the others become\n"
        "Rhubarb's stand-ins, G and X -> A, H -> C).  Each frame takes the\n"
        "shape of the nearest ARKit pose of --table (labelled poses, one a\n"
        "line, '<shape>[:<tag>] <arkit-shape>=<weight> ...'); runs shorter\n"
        "than --min-hold are merged into the neighbour nearer to their\n"
        "frames, and the runs become cues in whole centiseconds.  Writes\n"
        "<out-dir>/<key>.tsv, .json or .xml per utterance, byte-compatible\n"
        "with Rhubarb's exporters (tsv: '<start>\\t<shape>' lines and a last\n"
        "'<end>\\tX', A without X; json and xml: metadata soundFile and\n"
        "duration, then mouthCues with start, end and value).\n"
        "\n"
        "Usage: bsc-to-mouth-shapes [options] --names=<names-file> "
        "<bsc-rspecifier> <out-dir>\n"
        "e.g.: bsc-to-mouth-shapes --output-format=json "
        "--names=conf/bsc_names_51.txt ark:tests/data/bsc/ref51.txt "
        "/tmp/mouth_shapes\n";
    ParseOptions po(usage);
    std::string names_file, table_file = "conf/mouth_shapes_arkit.txt",
                format = "tsv", extended = "GHX", sound_file;
    double frame_rate = 60.0, min_hold = 0.05;
    po.Register("names", &names_file,
                "Names file of the input columns (required)");
    po.Register("table", &table_file,
                "Mouth shape poses in ARKit shapes (the default is relative "
                "to the current directory, the top of the tree)");
    po.Register("output-format", &format, "Output format: tsv, json or xml");
    po.Register("extended-shapes", &extended,
                "Extended mouth shapes to use, letters of G, H and X as "
                "Rhubarb's --extendedShapes ('' for the basic A-F only)");
    po.Register("min-hold", &min_hold,
                "Shortest cue in seconds (rounded up to whole frames; 0 "
                "keeps every frame's shape)");
    po.Register("frame-rate", &frame_rate, "Frames per second of the BSCs");
    po.Register("sound-file", &sound_file,
                "soundFile of the json and xml metadata; '{key}' in it is "
                "replaced by the utterance key (default: the key)");
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    if (names_file.empty()) LK_ERR << "--names is required";
    if (format != "tsv" && format != "json" && format != "xml")
      LK_ERR << "--output-format must be tsv, json or xml, got '" << format
             << "'";
    const MouthShapeSet shapes = MouthShapeSet::FromExtended(extended);
    if (!(frame_rate > 0) || !std::isfinite(frame_rate))
      LK_ERR << "--frame-rate must be > 0, got " << frame_rate;
    if (!(min_hold >= 0 && min_hold <= 10))
      LK_ERR << "--min-hold must be in [0, 10] seconds, got " << min_hold;
    const int32 min_frames = MinHoldFrames(min_hold, frame_rate);
    BscNames names = BscNames::Read(names_file);
    MouthShapeTable table = MouthShapeTable::Read(table_file);
    MouthShapeClassifier classifier(table, names);
    if (!classifier.MissingShapes().empty()) {
      std::string list;
      for (const std::string &s : classifier.MissingShapes())
        list += (list.empty() ? "" : ",") + s;
      LK_WARN << "Shapes of " << table.Source() << " that " << names_file
              << " lacks count as 0: " << list;
    }
    if (classifier.NumUsedShapes() == 0)
      LK_ERR << "no shape of " << table.Source() << " is in " << names_file
             << ": nothing to compare the poses with";
    if (!classifier.IgnoredShapes().empty()) {
      std::string list;
      for (const std::string &s : classifier.IgnoredShapes())
        list += (list.empty() ? "" : ",") + s;
      LK_LOG << "Input shapes no pose uses are ignored: " << list;
    }
    for (MouthShape s : {MouthShape::G, MouthShape::H, MouthShape::X})
      if (shapes.Has(s) && !table.HasPoseFor(s))
        LK_LOG << "Shape " << MouthShapeLetter(s) << " has no pose in "
               << table.Source() << " and is never chosen";
    const std::string out_dir = po.GetArg(2);
    const std::string ext = "." + format;
    const bool key_in_sound_file =
        sound_file.find("{key}") != std::string::npos;

    SequentialBaseFloatMatrixReader reader(po.GetArg(1));
    MakeDirectories(out_dir);  // once the input has opened
    int64 num_done = 0, num_fail = 0, num_frames = 0, num_cues = 0;
    int64 shortest = -1;  // shortest cue written, in centiseconds
    MatrixD cost;
    const MatrixF no_frames(0, names.Dim());
    for (; !reader.Done(); reader.Next()) {
      const std::string &key = reader.Key();
      // An empty utterance may come as 0 x 0 (Kaldi's empty matrix).
      const MatrixF &in = reader.Value().rows() == 0 ? no_frames
                                                     : reader.Value();
      if (in.cols() != names.Dim()) {
        LK_WARN << "Key '" << key << "': " << in.cols() << " columns, but "
                << names_file << " has " << names.Dim() << " names";
        ++num_fail;
        continue;
      }
      if (key.find('/') != std::string::npos) {
        LK_WARN << "Key '" << key << "' holds '/', cannot be a file name";
        ++num_fail;
        continue;
      }
      RhubarbAnimation anim;
      anim.shapes = shapes;
      std::ostringstream os;
      try {
        classifier.Costs(in, shapes, &cost);
        std::vector<MouthRun> runs = EnforceMinHold(
            MergeMouthRuns(CheapestShapes(cost)), cost, min_frames);
        anim.cues = RunsToCues(runs, frame_rate);
        anim.duration = FrameToCentiseconds(in.rows(), frame_rate);
        if (sound_file.empty()) {
          anim.sound_file = key;
        } else {
          anim.sound_file = sound_file;
          for (size_t p; (p = anim.sound_file.find("{key}")) !=
                         std::string::npos;)
            anim.sound_file.replace(p, 5, key);
          if (!key_in_sound_file && num_done == 1)
            LK_WARN << "--sound-file '" << sound_file << "' has no {key}: "
                    << "every utterance names the same sound file";
        }
        if (anim.cues.empty())
          LK_WARN << "Key '" << key << "': " << in.rows() << " frames, "
                  << "shorter than 0.01 s: no cues (Rhubarb's empty "
                  << "animation)";
        if (format == "tsv")
          WriteRhubarbTsv(anim, os);
        else if (format == "json")
          WriteRhubarbJson(anim, os);
        else
          WriteRhubarbXml(anim, os);
        WriteFileAtomic(out_dir + "/" + key + ext, os.str());
      } catch (const Error &e) {
        LK_WARN << "Key '" << key << "': " << e.message();
        ++num_fail;
        continue;
      }
      for (const MouthCue &c : anim.cues)
        if (shortest < 0 || c.end - c.start < shortest)
          shortest = c.end - c.start;
      num_frames += in.rows();
      num_cues += static_cast<int64>(anim.cues.size());
      ++num_done;
    }
    bool ok = reader.Close();
    LK_LOG << "Wrote " << num_done << " utterances (" << num_frames
           << " frames, " << num_cues << " cues, shortest "
           << FormatCentiseconds(shortest < 0 ? 0 : shortest) << " s) as "
           << format << " in " << out_dir << " with shapes A-F"
           << (shapes.ExtendedLetters().empty()
                   ? std::string()
                   : " and " + shapes.ExtendedLetters())
           << ", " << num_fail << " failed";
    return (ok && num_done > 0 && num_fail == 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}

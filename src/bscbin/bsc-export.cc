// bscbin/bsc-export.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include "base/log.h"
#include "bsc/bsc-formats.h"
#include "bsc/bsc-gltf.h"
#include "bsc/bsc-names.h"
#include "face/blendshape-model.h"
#include "matrix/table-types.h"
#include "util/kaldi-io.h"
#include "util/kaldi-table.h"
#include "util/parse-options.h"
#include "util/table-types.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Write blendshape coefficients in formats animation tools read, one\n"
        "file per utterance, <output-dir>/<key>.csv, .json or .glb:\n"
        "  livelink  CSV in the layout of the Live Link Face app (Timecode,\n"
        "            BlendShapeCount, the 52 ARKit shapes, 9 head and eye\n"
        "            rotations; shapes not in --names and rotations are 0)\n"
        "  csv       frame,time,<names> and one line per frame\n"
        "  json      {key, frame_rate, num_frames, duration, names, frames}\n"
        "  gltf      glTF 2.0 binary (.glb) for Blender, Unity, Unreal and\n"
        "            three.js: the --model mesh in metres with its blendshapes\n"
        "            as morph targets (ARKit names in mesh.extras.targetNames)\n"
        "            and the curves as a LINEAR weights animation, frame t at\n"
        "            --start-time + t / --frame-rate; model shapes not in\n"
        "            --names stay 0.  --durations (utt2dur) makes it last\n"
        "            as long as the audio.  Without --names the columns are\n"
        "            the model's shapes in its order.\n"
        "With '-' as output everything goes to stdout (json: one object a\n"
        "line; csv and livelink: a single utterance; not gltf).\n"
        "\n"
        "Usage: bsc-export [options] --names=<names-file> <bsc-rspecifier> "
        "<output-dir>|-\n"
        "e.g.: bsc-export --format=livelink --names=conf/bsc_names_51.txt "
        "ark:tests/data/bsc/ref51.txt /tmp\n"
        "e.g.: bsc-export --format=gltf --model=models/generic/generic.mdl "
        "--names=conf/bsc_names_51.txt ark:tests/data/bsc/ref51.txt /tmp\n";
    ParseOptions po(usage);
    std::string names_file, format = "livelink", model_file, durations;
    double frame_rate = 60.0, timecode_rate = 0.0, start_time = 0.0;
    GltfExportOptions gltf_opts;
    po.Register("names", &names_file,
                "Names file of the columns (required, except for gltf)");
    po.Register("format", &format, "Output format: livelink, csv, json or gltf");
    po.Register("frame-rate", &frame_rate, "Frames per second of the BSCs");
    po.Register("timecode-rate", &timecode_rate,
                "Rate at which livelink timecodes count frames (0: "
                "--frame-rate rounded up)");
    po.Register("start-time", &start_time,
                "Time in seconds of the first frame (livelink timecodes, "
                "gltf keys)");
    po.Register("model", &model_file,
                "gltf: face model (model file or OBJ rig directory)");
    po.Register("durations", &durations,
                "gltf: audio durations in seconds, an utt2dur file or a "
                "table rspecifier (e.g. ark,t:data/utt2dur); a last key at "
                "the audio's end holds the last frame");
    gltf_opts.Register(&po);
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    const bool gltf = (format == "gltf");
    if (format != "livelink" && format != "csv" && format != "json" && !gltf)
      LK_ERR << "--format must be livelink, csv, json or gltf, got '" << format
             << "'";
    if (names_file.empty() && !gltf) LK_ERR << "--names is required";
    if (gltf && model_file.empty()) LK_ERR << "--format=gltf needs --model";
    if (!gltf && (!model_file.empty() || !durations.empty()))
      LK_ERR << "--model and --durations are for --format=gltf only";
    if (!(frame_rate > 0) || timecode_rate < 0 || start_time < 0)
      LK_ERR
          << "--frame-rate must be > 0, --timecode-rate and --start-time >= 0";
    gltf_opts.Validate();
    if (timecode_rate == 0) timecode_rate = std::ceil(frame_rate - 1e-9);
    BscNames names;
    if (!names_file.empty()) names = BscNames::Read(names_file);
    const std::string out_dir = po.GetArg(2);
    const bool to_stdout = (out_dir == "-");
    if (to_stdout && gltf)
      LK_ERR << "--format=gltf writes one .glb per utterance: give an output "
                "directory, not '-'";
    const std::string ext =
        gltf ? ".glb" : format == "json" ? ".json" : ".csv";

    // The glTF mesh and morph targets are built once for every utterance.
    std::unique_ptr<GltfFaceWriter> gltf_writer;
    std::vector<int32> column_to_shape;
    int32 num_shapes = 0;
    RandomAccessDoubleReader duration_reader;
    if (gltf) {
      BlendshapeModel model;
      ReadBlendshapeModel(model_file, &model);
      column_to_shape = MapBscNamesToModel(names, model, model_file);
      num_shapes = model.NumShapes();
      gltf_writer.reset(new GltfFaceWriter(model, gltf_opts));
      if (!durations.empty()) {
        // A plain utt2dur file is read as the text table it is.
        std::string spec = durations;
        std::string unused_name;
        RspecifierOptions unused_opts;
        if (ClassifyRspecifier(durations, &unused_name, &unused_opts) ==
            RspecifierType::kNone)
          spec = "ark,t:" + durations;
        if (!duration_reader.Open(spec))
          LK_ERR << "cannot open --durations " << durations;
      }
    }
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
        if (gltf) {
          double duration = 0;
          if (duration_reader.IsOpen()) {
            if (!duration_reader.HasKey(key))
              LK_ERR << "no duration in " << durations;
            duration = duration_reader.Value(key);
            if (!(duration > 0) || !std::isfinite(duration))
              LK_ERR << "duration " << duration << " in " << durations
                     << " is not > 0";
          }
          GltfAnimation anim;
          MakeGltfAnimation(bsc, names, column_to_shape, num_shapes,
                            frame_rate, start_time, duration, &anim);
          os << gltf_writer->MakeGlb(key, anim);
        } else {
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
        }
      } catch (const Error &e) {
        LK_WARN << "Key '" << key << "': " << e.message();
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

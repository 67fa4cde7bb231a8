// bscbin/bsc-postprocess.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "bsc/bsc-postprocess.h"

#include <iostream>
#include <memory>

#include "base/log.h"
#include "bsc/bsc-names.h"
#include "bsc/bsc-rest-gate.h"
#include "matrix/table-types.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Post-process predicted blendshape coefficients before rendering (the\n"
        "paper's section 4.2): moving median of --median-window frames; bias\n"
        "normalisation, i.e. per coefficient the moving minimum over\n"
        "--bias-window frames, averaged over --bias-average-window frames and\n"
        "subtracted; scaling by --global-scale, by --extra-scale for\n"
        "--extra-scale-names and by --scales-file; clamping to [0, 1].\n"
        "Frames beyond an utterance's ends count as copies of its first and\n"
        "last frames.  --online runs the streaming form (same numbers; output\n"
        "delay printed with --verbose=1).  With --vad-rspecifier (compute-vad\n"
        "at the BSC rate) the face goes to rest in pauses longer than\n"
        "--vad-min-silence: the coefficients are multiplied by a gain that\n"
        "falls from 1 in speech to 0 over --vad-ramp seconds (before clamping).\n"
        "\n"
        "Usage: bsc-postprocess [options] --names=<names-file> "
        "<bsc-rspecifier> <bsc-wspecifier>\n"
        "e.g.: bsc-postprocess --names=conf/bsc_names_speech32.txt "
        "ark:tests/data/bsc/pred32.txt ark,t:-\n";
    ParseOptions po(usage);
    BscPostprocessOptions opts;
    std::string names_file, vad_rspecifier;
    bool online = false;
    int32 length_tolerance = 2;
    BscRestGateOptions gate_opts;
    opts.Register(&po);
    gate_opts.Register(&po);
    po.Register("vad-rspecifier", &vad_rspecifier,
                "Per-utterance voice activity (1 speech, 0 pause; compute-vad "
                "at the BSC rate): the face rests in the pauses");
    po.Register("length-tolerance", &length_tolerance,
                "Frames by which the voice activity may be shorter or longer "
                "than the BSCs (a different framing of the same audio)");
    po.Register("names", &names_file,
                "Names file of the input columns (required), e.g. "
                "conf/bsc_names_speech32.txt");
    std::string closure_rspecifier, closure_pose_spec;
    BscClosureGateOptions closure_opts;
    closure_opts.Register(&po);
    po.Register("closure-rspecifier", &closure_rspecifier,
                "Per-utterance closure decisions (0 where the lips close, 1 "
                "elsewhere; compute-vad-from-posteriors with the p, b, m "
                "phones): the face closes its lips there, however short the "
                "run (with --vad-rspecifier, the two gates apply)");
    po.Register("closure-pose", &closure_pose_spec,
                "The face the closure gate moves to, name=value,... (e.g. "
                "the PP line of conf/visemes_arkit.txt: pressed lips); "
                "empty: the neutral face");
    po.Register("online", &online,
                "Process frame by frame with the streaming post-processor");
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    if (names_file.empty()) LK_ERR << "--names is required";
    opts.Validate();
    gate_opts.Validate();
    if (length_tolerance < 0 || length_tolerance > 1000)
      LK_ERR << "--length-tolerance must be in [0, 1000], got " << length_tolerance;
    if (online && !vad_rspecifier.empty())
      LK_ERR << "--vad-rspecifier needs the whole utterance (a pause is known "
                "to be long only at its end); it cannot be used with --online";
    if (online && !closure_rspecifier.empty())
      LK_ERR << "--closure-rspecifier works on whole utterances; it cannot be "
                "used with --online";
    closure_opts.frame_rate = gate_opts.frame_rate;
    closure_opts.Validate();
    RandomAccessBaseFloatVectorReader closure_reader;
    if (!closure_rspecifier.empty() && !closure_reader.Open(closure_rspecifier))
      LK_ERR << "cannot open --closure-rspecifier " << closure_rspecifier;
    RandomAccessBaseFloatVectorReader vad_reader;
    if (!vad_rspecifier.empty() && !vad_reader.Open(vad_rspecifier))
      LK_ERR << "cannot open --vad-rspecifier " << vad_rspecifier;
    BscNames names = BscNames::Read(names_file);
    VectorD scales = ComputeBscScales(opts, names);
    const VectorF closure_pose = ParseClosurePose(closure_pose_spec, names);
    if (!closure_pose_spec.empty() && closure_rspecifier.empty())
      LK_ERR << "--closure-pose needs --closure-rspecifier";
    std::unique_ptr<OnlineBscPostprocessor> streamer;
    if (online) {
      streamer.reset(new OnlineBscPostprocessor(opts, scales));
      LK_VLOG(1) << "streaming delay " << streamer->Delay() << " frames";
    }
    SequentialBaseFloatMatrixReader reader(po.GetArg(1));
    BaseFloatMatrixWriter writer(po.GetArg(2));
    int64 num_done = 0, num_fail = 0;
    MatrixF out;
    for (; !reader.Done(); reader.Next()) {
      const std::string &key = reader.Key();
      const MatrixF &in = reader.Value();
      try {
        if (in.cols() != names.Dim())
          LK_ERR << in.cols() << " columns, but " << names_file << " has "
                 << names.Dim() << " names";
        if (streamer) {
          streamer->Reset();
          out.resize(in.rows(), in.cols());
          int64 t_out = 0;
          VectorF frame;
          for (int64 t = 0; t < in.rows(); ++t) {
            streamer->AcceptFrame(in.row(t).transpose());
            while (streamer->GetFrame(&frame))
              out.row(t_out++) = frame.transpose();
          }
          streamer->InputFinished();
          while (streamer->GetFrame(&frame))
            out.row(t_out++) = frame.transpose();
        } else if (vad_reader.IsOpen() || closure_reader.IsOpen()) {
          VectorF gain, closure;
          if (vad_reader.IsOpen()) {
            if (!vad_reader.HasKey(key))
              LK_ERR << "no voice activity in " << vad_rspecifier;
            ComputeRestGate(gate_opts, vad_reader.Value(key), &gain);
          }
          if (closure_reader.IsOpen()) {
            if (!closure_reader.HasKey(key))
              LK_ERR << "no closure decisions in " << closure_rspecifier;
            ComputeClosureGate(closure_opts, closure_reader.Value(key), &closure);
          }
          PostprocessBscGated(opts, scales, vad_reader.IsOpen() ? &gain : nullptr,
                              closure_reader.IsOpen() ? &closure : nullptr,
                              closure_pose, length_tolerance, in, &out);
        } else {
          PostprocessBsc(opts, scales, in, &out);
        }
      } catch (const Error &e) {
        LK_WARN << "Key '" << key << "': " << e.message();
        ++num_fail;
        continue;
      }
      writer.Write(key, out);
      ++num_done;
    }
    bool ok = reader.Close();
    ok = writer.Close() && ok;
    LK_LOG << "Post-processed " << num_done << " utterances, " << num_fail
           << " failed.";
    return (ok && num_done > 0 && num_fail == 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}

// avsynthbin/phones-to-bsc.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <cmath>
#include <iostream>
#include <map>

#include "avsynth/viseme-trajectory.h"
#include "base/log.h"
#include "matrix/table-types.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Make ground-truth blendshape trajectories of the synthetic\n"
        "audio-visual world from phone timings: viseme targets with\n"
        "dominance-function coarticulation (conf/visemes.txt), plus blinks,\n"
        "brow raises, smiles and head motion that audio cannot predict.\n"
        "Frame t is the instant t / --frame-rate seconds.\n"
        "\n"
        "Usage: phones-to-bsc [options] <phones-ctm> <bsc-wspecifier> "
        "[<head-pose-wspecifier>]\n"
        "e.g.: phones-to-bsc --names=../../conf/bsc_names_51.txt "
        "--visemes=../../conf/visemes.txt avsynth/phones.ctm ark,t:-\n";
    ParseOptions po(usage);
    std::string names_file = "conf/bsc_names_51.txt";
    std::string visemes_file = "conf/visemes.txt";
    std::string utt2dur_rspecifier;
    double frame_rate = 60.0;
    int32 seed = 1;
    bool motion = true;
    CoarticulationOptions coart;
    MotionOptions mopts;
    po.Register("names", &names_file, "Blendshape names file (column order)");
    po.Register("visemes", &visemes_file, "Viseme table");
    po.Register("utt2dur", &utt2dur_rspecifier,
                "Utterance durations in seconds (e.g. ark,t:data/utt2dur); "
                "default: the end of the last phone");
    po.Register("frame-rate", &frame_rate, "Video frames per second");
    po.Register("seed", &seed, "Seed of the speech-independent motion");
    po.Register("motion", &motion,
                "Add blinks, brow raises, smiles and head motion");
    coart.Register(&po);
    mopts.Register(&po);
    po.Read(argc, argv);
    if (po.NumArgs() != 2 && po.NumArgs() != 3) {
      po.PrintUsage();
      return 1;
    }
    if (!(frame_rate > 0)) LK_ERR << "--frame-rate must be positive";
    coart.Validate();
    mopts.Validate();
    BscNames names = BscNames::Read(names_file);
    VisemeTable table = VisemeTable::Read(visemes_file, names);
    std::map<std::string, std::vector<PhoneSegment>> ctm;
    ReadPhoneCtm(po.GetArg(1), &ctm);
    RandomAccessBaseFloatReader utt2dur;
    if (!utt2dur_rspecifier.empty() && !utt2dur.Open(utt2dur_rspecifier))
      LK_ERR << "Cannot open " << utt2dur_rspecifier;
    BaseFloatMatrixWriter bsc_writer(po.GetArg(2));
    BaseFloatMatrixWriter pose_writer;
    if (po.NumArgs() == 3 && !pose_writer.Open(po.GetArg(3)))
      LK_ERR << "Cannot open " << po.GetArg(3);
    int64 num_done = 0, num_fail = 0, num_frames_total = 0;
    for (const auto &kv : ctm) {
      const std::string &key = kv.first;
      try {
        double dur = kv.second.empty() ? 0.0 : kv.second.back().end;
        if (utt2dur.IsOpen()) {
          if (!utt2dur.HasKey(key)) {
            LK_WARN << "No duration for utterance " << key << " in "
                    << utt2dur_rspecifier << "; skipping it";
            num_fail++;
            continue;
          }
          dur = utt2dur.Value(key);
        }
        int32 num_frames = static_cast<int32>(std::floor(dur * frame_rate)) + 1;
        MatrixF bsc = SynthesizeSpeechBsc(kv.second, table, coart, names.Dim(),
                                          num_frames, frame_rate);
        MatrixF pose = MatrixF::Zero(num_frames, 6);
        if (motion)
          AddSpeechIndependentMotion(mopts, names, frame_rate,
                                     static_cast<uint64>(seed), key, &bsc, &pose);
        bsc_writer.Write(key, bsc);
        if (pose_writer.IsOpen()) pose_writer.Write(key, pose);
        num_done++;
        num_frames_total += num_frames;
      } catch (const Error &e) {
        LK_WARN << "Utterance " << key << ": " << e.message();
        num_fail++;
      }
    }
    bool ok = bsc_writer.Close();
    if (pose_writer.IsOpen()) ok = pose_writer.Close() && ok;
    LK_LOG << "Made trajectories for " << num_done << " utterances ("
           << num_frames_total << " frames at " << frame_rate << " fps), "
           << num_fail << " failed.";
    return (ok && num_fail == 0 && num_done > 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}

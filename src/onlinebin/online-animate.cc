// onlinebin/online-animate.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/log.h"
#include "base/timer.h"
#include "bsc/bsc-formats.h"
#include "feat/wave-reader.h"
#include "matrix/table-types.h"
#include "nnet/nnet-math.h"
#include "nnet/nnet-int8.h"
#include "online/online-lipsync.h"
#include "util/parse-options.h"

namespace lipkit {
namespace {

// Reads raw little-endian 16-bit mono PCM from a file descriptor as it
// comes (a pipe from arecord gives whatever is there, never more than asked).
class RawPcmReader {
 public:
  explicit RawPcmReader(int fd) : fd_(fd) {}
  // Up to max samples; 0 at the end of the stream.
  int64 Read(float *buf, int64 max) {
    std::vector<unsigned char> &bytes = bytes_;
    bytes.resize(static_cast<size_t>(max) * 2);
    size_t have = 0;
    if (odd_) { bytes[0] = odd_byte_; have = 1; odd_ = false; }
    while (true) {
      ssize_t got = ::read(fd_, bytes.data() + have, bytes.size() - have);
      if (got < 0 && errno == EINTR) continue;
      if (got < 0) LK_ERR << "Error reading the standard input: " << std::strerror(errno);
      have += static_cast<size_t>(got);
      if (got == 0 || have >= 2) break;
    }
    const int64 n = static_cast<int64>(have / 2);
    for (int64 i = 0; i < n; ++i)
      buf[i] = static_cast<float>(static_cast<int16_t>(
          static_cast<uint16_t>(bytes[2 * i]) |
          (static_cast<uint16_t>(bytes[2 * i + 1]) << 8)));
    if (have % 2) { odd_ = true; odd_byte_ = bytes[have - 1]; }
    if (n == 0 && odd_) LK_ERR << "The standard input ended in the middle of a sample";
    return n;
  }

 private:
  int fd_;
  std::vector<unsigned char> bytes_;
  bool odd_ = false;
  unsigned char odd_byte_ = 0;
};

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  size_t k = static_cast<size_t>(std::ceil(p * v.size())) ;
  k = std::min(std::max<size_t>(k, 1), v.size()) - 1;
  return v[k];
}

}  // namespace
}  // namespace lipkit

int main(int argc, char *argv[]) {
  using namespace lipkit;
  PreferFastBlasKernels(argv);
  try {
    const char *usage =
        "Live lip sync: blendshape coefficients from speech as it arrives,\n"
        "each frame written (and flushed) the moment it is ready.  Runs\n"
        "compute-lmfb | nnet-forward | bsc-postprocess of a regressor\n"
        "directory (final.nnet, fbank.conf, target_names.txt, optionally\n"
        "postprocess.conf) incrementally; once the input ends the frames equal\n"
        "that pipe's with the same, causal, post-processing.  Prints the\n"
        "look-ahead (the network's right context, the median's half window\n"
        "and the frame length) in milliseconds.\n"
        "<audio> is an audio file (WAV, FLAC, ... at any rate: resampled as\n"
        "compute-lmfb --resample=true does), or - for raw 16-bit little-endian\n"
        "mono PCM on stdin at --sample-rate.  <output> is a file or - (stdout).\n"
        "--output-format: csv (Live Link Face rows, as bsc-export writes them),\n"
        "jsonl (one JSON object per frame: frame, time and named values) or ark\n"
        "(a Kaldi archive of the whole utterance, written at the end).\n"
        "\n"
        "Usage: online-animate [options] <regressor-dir> <audio> <output>\n"
        "e.g.: online-animate --output-format=jsonl online/regressor "
        "wav/espeak_01.wav -\n"
        "live, from the microphone (egs/synth/s5's regressor):\n"
        "      arecord -q -f S16_LE -r 16000 -c 1 | online-animate "
        "exp/regress_am - -\n";
    ParseOptions po(usage);
    OnlineLipSyncOptions opts;
    opts.Register(&po);
    std::string output_format = "csv", utt;
    float sample_rate = 16000.0f, chunk_ms = 10.0f;
    double timecode_rate = 0.0, start_time = 0.0;
    int32 channel = 0;
    po.Register("output-format", &output_format, "csv, jsonl or ark");
    po.Register("sample-rate", &sample_rate,
                "Sample rate of raw PCM on stdin (<audio> = -), in Hz");
    po.Register("chunk-ms", &chunk_ms,
                "Milliseconds of audio read and processed at a time (from a "
                "file; stdin gives whatever has arrived, up to this much)");
    po.Register("channel", &channel, "Channel of a multi-channel audio file");
    po.Register("utt", &utt,
                "Utterance id of --output-format=ark (default: the audio "
                "file's name without extension, or 'stdin')");
    po.Register("timecode-rate", &timecode_rate,
                "Rate at which csv timecodes count frames (0: the frame rate "
                "rounded up, as bsc-export)");
    po.Register("start-time", &start_time,
                "Time in seconds of the first frame (csv timecodes and jsonl)");
    po.Read(argc, argv);
    if (po.NumArgs() != 3) {
      po.PrintUsage();
      return 1;
    }
    if (output_format != "csv" && output_format != "jsonl" && output_format != "ark")
      LK_ERR << "--output-format must be csv, jsonl or ark, got '" << output_format << "'";
    if (!(sample_rate >= 1000.0f && sample_rate <= 384000.0f))
      LK_ERR << "--sample-rate must be in [1000, 384000] Hz, got " << sample_rate;
    if (!(chunk_ms > 0.0f && chunk_ms <= 10000.0f))
      LK_ERR << "--chunk-ms must be in (0, 10000], got " << chunk_ms;
    if (!(timecode_rate >= 0.0 && timecode_rate < 1000.0) ||
        !(start_time >= 0.0 && std::isfinite(start_time)))
      LK_ERR << "--timecode-rate must be in [0, 1000) and --start-time >= 0";
    const std::string dir = po.GetArg(1), audio = po.GetArg(2),
                      output = po.GetArg(3);

    LipSyncModel model(dir, opts);
    OnlineLipSync lipsync(&model);
    const double fps = model.FrameRate();
    if (timecode_rate == 0) timecode_rate = std::ceil(fps - 1e-9);
    LK_LOG << "look-ahead " << lipsync.LookAheadMs() << " ms: "
           << lipsync.NetworkRightContext() << " frames of network right context + "
           << lipsync.PostprocessDelay() << " of post-processing"
           << (opts.frames_per_chunk > 1
                   ? " + " + std::to_string(opts.frames_per_chunk - 1) + " of --frames-per-chunk"
                   : std::string())
           << " at " << fps
           << " fps, plus the " << model.GetFbankOptions().frame_opts.frame_length_ms
           << " ms frame; post-processing: "
           << (!model.Postprocess() ? std::string("off")
               : model.PostprocessSource().empty() ? std::string("bsc-postprocess's defaults")
               : model.PostprocessSource())
           << (model.Postprocess() && opts.causal_bias ? " (causal bias)" : "")
           << (opts.int8 ? (Int8UsesVnni() ? "; int8, AVX-512 VNNI kernel"
                                           : "; int8, portable kernel (this CPU has no "
                                             "AVX-512 VNNI: slower than float)")
                         : "");

    // Input.
    std::unique_ptr<WaveSource> wave;
    std::unique_ptr<RawPcmReader> raw;
    float rate = sample_rate;
    if (audio == "-") {
      raw.reset(new RawPcmReader(0));
      if (utt.empty()) utt = "stdin";
    } else {
      wave.reset(new WaveSource);
      wave->Open(audio);
      rate = wave->SampFreq();
      if (channel < 0 || channel >= wave->NumChannels())
        LK_ERR << audio << " has " << wave->NumChannels() << " channel(s); --channel="
               << channel << " does not exist";
      if (utt.empty()) {
        utt = audio.substr(audio.find_last_of('/') + 1);
        const size_t dot = utt.find_last_of('.');
        if (dot != std::string::npos && dot > 0) utt.erase(dot);
      }
    }
    const int64 chunk = std::max<int64>(1, static_cast<int64>(rate * chunk_ms / 1000.0f));

    // Output.
    std::ofstream file;
    std::ostream *os = &std::cout;
    std::unique_ptr<BaseFloatMatrixWriter> ark;
    if (output_format == "ark") {
      ark.reset(new BaseFloatMatrixWriter("ark:" + output));
    } else if (output != "-") {
      file.open(output, std::ios::binary);
      if (!file) LK_ERR << "Cannot open " << output << " for writing: " << std::strerror(errno);
      os = &file;
    }
    const BscNames &names = lipsync.Names();
    std::unique_ptr<LiveLinkCsvStream> csv;
    if (output_format == "csv") {
      csv.reset(new LiveLinkCsvStream(names, fps, timecode_rate, start_time));
      csv->Header(*os);
      os->flush();
    }
    std::vector<std::string> json_names;
    for (int32 j = 0; j < names.Dim(); ++j)
      json_names.push_back(nlohmann::json(names.Name(j)).dump());

    std::vector<float> all;  // --output-format=ark: every frame, row after row
    int64 num_written = 0, num_samples = 0;
    VectorF frame;
    auto write_ready = [&]() {
      const int64 n = lipsync.NumFramesReady();
      if (n == num_written) return;
      for (int64 t = num_written; t < n; ++t) {
        lipsync.GetFrame(t, &frame);
        if (output_format == "csv") {
          csv->Row(t, frame.data(), *os);
        } else if (output_format == "jsonl") {
          *os << "{\"frame\":" << t << ",\"time\":"
              << FloatToShortestString(static_cast<float>(start_time + t / fps))
              << ",\"values\":{";
          for (int32 j = 0; j < names.Dim(); ++j)
            *os << (j ? "," : "") << json_names[j] << ':'
                << FloatToShortestString(frame(j));
          *os << "}}\n";
        } else {
          all.insert(all.end(), frame.data(), frame.data() + frame.size());
        }
      }
      lipsync.DiscardFramesBefore(n);
      num_written = n;
      if (output_format != "ark") {
        os->flush();
        if (!*os) LK_ERR << "Cannot write to " << (output == "-" ? "stdout" : output);
      }
    };

    std::vector<float> buf(static_cast<size_t>(chunk) * (wave ? wave->NumChannels() : 1));
    std::vector<float> mono(chunk);
    std::vector<double> chunk_ms_used;
    Timer total;
    double compute = 0.0;
    while (true) {
      int64 got;
      if (raw) {
        got = raw->Read(mono.data(), chunk);
      } else {
        got = wave->ReadFrames(buf.data(), chunk);
        const int32 nc = wave->NumChannels();
        for (int64 i = 0; i < got; ++i) mono[i] = buf[i * nc + channel];
      }
      if (got == 0) break;
      Timer t;
      lipsync.AcceptWaveform(rate, mono.data(), got);
      write_ready();
      const double e = t.Elapsed();
      compute += e;
      chunk_ms_used.push_back(1000.0 * e);
      num_samples += got;
    }
    if (wave) wave->Close();
    if (num_samples == 0)
      LK_ERR << (audio == "-" ? std::string("the standard input") : audio)
             << " holds no samples";
    Timer t;
    lipsync.InputFinished();
    write_ready();
    compute += t.Elapsed();
    if (ark) {
      ark->Write(utt, Eigen::Map<const MatrixF>(all.data(), num_written, names.Dim()));
      if (!ark->Close()) LK_ERR << "Cannot write the archive " << output;
    }
    if (file.is_open()) {
      file.close();
      if (!file) LK_ERR << "Cannot write " << output;
    }
    const double dur = num_samples / static_cast<double>(rate);
    LK_LOG << "Wrote " << num_written << " frames (" << dur << " s of audio at "
           << rate << " Hz) in " << chunk_ms_used.size() << " chunks of "
           << chunk_ms << " ms; compute " << compute << " s ("
           << (compute > 0 ? dur / compute : 0) << "x real time), per chunk p50 "
           << Percentile(chunk_ms_used, 0.5) << " ms, p99 "
           << Percentile(chunk_ms_used, 0.99) << " ms; wall " << total.Elapsed() << " s";
    return num_written > 0 ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}

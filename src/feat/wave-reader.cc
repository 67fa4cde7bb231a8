// feat/wave-reader.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "feat/wave-reader.h"

#include <sndfile.h>
#include <sys/wait.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <regex>

#include "base/log.h"
#include "base/read-limits.h"
#include "util/kaldi-io.h"

namespace lipkit {

namespace {

// Virtual I/O over a byte range of an open file (a RIFF entry inside a
// wave archive) or over bytes in memory (an entry read from a stream).
struct VirtualFile {
  FILE *file = nullptr;  // null: memory
  int64 base = 0, length = 0, pos = 0;
  std::string bytes;
};

sf_count_t VioLength(void *user) {
  return static_cast<VirtualFile *>(user)->length;
}

sf_count_t VioSeek(sf_count_t offset, int whence, void *user) {
  VirtualFile *v = static_cast<VirtualFile *>(user);
  int64 p = offset;
  if (whence == SEEK_CUR) p += v->pos;
  if (whence == SEEK_END) p += v->length;
  if (p < 0 || p > v->length) return -1;
  v->pos = p;
  return p;
}

sf_count_t VioRead(void *ptr, sf_count_t count, void *user) {
  VirtualFile *v = static_cast<VirtualFile *>(user);
  const int64 n = std::max<int64>(0, std::min<int64>(count, v->length - v->pos));
  if (n == 0) return 0;
  if (v->file == nullptr) {
    std::memcpy(ptr, v->bytes.data() + v->pos, n);
    v->pos += n;
    return n;
  }
  if (fseeko(v->file, v->base + v->pos, SEEK_SET) != 0) return 0;
  const size_t got = fread(ptr, 1, n, v->file);
  v->pos += got;
  return static_cast<sf_count_t>(got);
}

sf_count_t VioWrite(const void *, sf_count_t, void *) { return 0; }

sf_count_t VioTell(void *user) { return static_cast<VirtualFile *>(user)->pos; }

uint32 ReadLe32(const unsigned char *p) {
  return uint32(p[0]) | (uint32(p[1]) << 8) | (uint32(p[2]) << 16) |
         (uint32(p[3]) << 24);
}

// libsndfile reads a file whose header promises more data than it holds
// (it logs "data : 32000 (should be 8000)") as far as the data goes; Kaldi
// warns in that case, and so does lipkit, naming the file.
void WarnIfHeaderPromisesMore(SNDFILE *snd, const std::string &name) {
  char log[4096];
  log[0] = '\0';
  sf_command(snd, SFC_GET_LOG_INFO, log, sizeof(log));
  static const std::regex re("(^|\n)data : ([0-9]+) \\(should be ([0-9]+)\\)");
  std::cmatch m;
  if (std::regex_search(log, m, re))
    LK_WARN << "Audio " << name << ": its header promises " << m[2]
            << " bytes of sample data but the file holds " << m[3]
            << " (truncated file?); reading the samples there are";
}

}  // namespace

struct WaveSource::Impl {
  SNDFILE *snd = nullptr;
  FILE *pipe = nullptr;
  FILE *file = nullptr;  // for archive offsets
  std::string command;
  VirtualFile vfile;
  SF_VIRTUAL_IO vio{VioLength, VioSeek, VioRead, VioWrite, VioTell};
  ~Impl() {
    if (snd) sf_close(snd);
    if (pipe) pclose(pipe);
    if (file) fclose(file);
  }
};

WaveSource::WaveSource() {}
WaveSource::~WaveSource() {}

void WaveSource::Open(const std::string &rxfilename) {
  impl_.reset(new Impl);
  name_ = rxfilename;
  SF_INFO info;
  std::memset(&info, 0, sizeof(info));
  const InputType type = ClassifyRxfilename(rxfilename);
  bool pipe = false;
  if (type == InputType::kFile) {
    impl_->snd = sf_open(rxfilename.c_str(), SFM_READ, &info);
  } else if (type == InputType::kPipe) {
    std::string cmd = rxfilename.substr(0, rxfilename.find_last_of('|'));
    impl_->command = cmd;
    impl_->pipe = popen(cmd.c_str(), "r");
    if (impl_->pipe == nullptr)
      LK_ERR << "Could not run command '" << cmd << "': " << strerror(errno);
    impl_->snd = sf_open_fd(fileno(impl_->pipe), SFM_READ, &info, 0);
    pipe = true;
  } else if (type == InputType::kOffsetFile) {
    const size_t colon = rxfilename.find_last_of(':');
    const std::string path = rxfilename.substr(0, colon);
    const int64 offset = std::stoll(rxfilename.substr(colon + 1));
    impl_->file = fopen(path.c_str(), "rb");
    if (impl_->file == nullptr)
      LK_ERR << "Could not open wave archive " << path << ": "
             << strerror(errno);
    unsigned char hdr[8];
    if (fseeko(impl_->file, offset, SEEK_SET) != 0 ||
        fread(hdr, 1, 8, impl_->file) != 8 || std::memcmp(hdr, "RIFF", 4) != 0)
      LK_ERR << "No RIFF wave data at byte offset " << offset << " of "
             << path;
    impl_->vfile.file = impl_->file;
    impl_->vfile.base = offset;
    impl_->vfile.length = int64(ReadLe32(hdr + 4)) + 8;
    // No further than the archive's end, whatever the entry's header says.
    if (fseeko(impl_->file, 0, SEEK_END) == 0) {
      const int64 end = ftello(impl_->file);
      if (end >= offset)
        impl_->vfile.length = std::min(impl_->vfile.length, end - offset);
    }
    impl_->snd = sf_open_virtual(&impl_->vio, SFM_READ, &info, &impl_->vfile);
  } else if (type == InputType::kStandard) {
    impl_->snd = sf_open_fd(0, SFM_READ, &info, 0);
    pipe = true;
  } else {
    LK_ERR << "Invalid wave filename '" << rxfilename << "'";
  }
  if (impl_->snd == nullptr) {
    const char *why = sf_strerror(nullptr);
    LK_ERR << "Could not read audio from " << PrintableRxfilename(rxfilename)
           << ": " << why;
  }
  samp_freq_ = static_cast<float>(info.samplerate);
  num_channels_ = info.channels;
  num_samples_ = pipe ? -1 : static_cast<int64>(info.frames);
  if (!pipe) WarnIfHeaderPromisesMore(impl_->snd, PrintableRxfilename(rxfilename));
  OpenCommon(rxfilename);
}

void WaveSource::OpenMemory(std::string bytes, const std::string &name) {
  impl_.reset(new Impl);
  name_ = name;
  impl_->vfile.bytes = std::move(bytes);
  impl_->vfile.length = static_cast<int64>(impl_->vfile.bytes.size());
  SF_INFO info;
  std::memset(&info, 0, sizeof(info));
  impl_->snd = sf_open_virtual(&impl_->vio, SFM_READ, &info, &impl_->vfile);
  if (impl_->snd == nullptr)
    LK_ERR << "Could not read audio from " << name << ": "
           << sf_strerror(nullptr);
  samp_freq_ = static_cast<float>(info.samplerate);
  num_channels_ = info.channels;
  num_samples_ = static_cast<int64>(info.frames);
  WarnIfHeaderPromisesMore(impl_->snd, name);
  OpenCommon(name);
}

void WaveSource::OpenCommon(const std::string &name) {
  if (num_channels_ < 1)
    LK_ERR << "Audio " << name << " has " << num_channels_ << " channels";
  if (!(samp_freq_ > 0.0f))
    LK_ERR << "Audio " << name << " has sample rate " << samp_freq_;
  // The shared limit of base/read-limits.h (the length of a pipe is not
  // known here; what it delivers is counted as it arrives).
  if (num_samples_ > 0)
    CheckReadSize("audio " + PrintableRxfilename(name) + " (samples x channels)",
                  num_samples_, num_channels_);
  frames_read_ = 0;
  // Integer formats come back divided by 2^(bits-1); floats as stored.
  sf_command(impl_->snd, SFC_SET_NORM_FLOAT, nullptr, SF_TRUE);
}

int64 WaveSource::ReadFrames(float *buf, int64 max) {
  LK_ASSERT(impl_ && impl_->snd);
  const sf_count_t got = sf_readf_float(impl_->snd, buf, max);
  if (got < 0) LK_ERR << "Error reading audio from " << name_;
  const int64 n = static_cast<int64>(got) * num_channels_;
  for (int64 i = 0; i < n; i++) {
    buf[i] *= kWaveScale;
    // Float files can hold NaN, infinity or values that overflow once
    // scaled (3e38); features of them would be NaN without a word.
    if (!std::isfinite(buf[i]))
      LK_ERR << "Audio " << PrintableRxfilename(name_) << ": sample "
             << frames_read_ + i / num_channels_ << " (channel "
             << i % num_channels_ << ") is "
             << (std::isnan(buf[i]) ? "NaN" : "infinite or too large")
             << "; expected finite samples (float WAV with NaN or huge "
             << "values?)";
  }
  frames_read_ += got;
  if (got == 0 && sf_error(impl_->snd) != SF_ERR_NO_ERROR)
    LK_ERR << "Error reading audio from " << name_ << ": "
           << sf_strerror(impl_->snd);
  return got;
}

void WaveSource::ReadAll(MatrixF *data) {
  std::vector<float> all, block(65536 * num_channels_);
  int64 got;
  while ((got = ReadFrames(block.data(), 65536)) > 0)
    all.insert(all.end(), block.begin(), block.begin() + got * num_channels_);
  const int64 n = static_cast<int64>(all.size()) / num_channels_;
  data->resize(num_channels_, n);
  for (int64 i = 0; i < n; i++)
    for (int32 c = 0; c < num_channels_; c++)
      (*data)(c, i) = all[i * num_channels_ + c];
}

void WaveSource::Close() {
  if (!impl_) return;
  if (impl_->snd) sf_close(impl_->snd);
  impl_->snd = nullptr;
  if (impl_->pipe) {
    // Drain what the command still writes, so it does not die of SIGPIPE
    // only because we stopped reading at the end of its audio.
    char sink[4096];
    while (fread(sink, 1, sizeof(sink), impl_->pipe) > 0) {
    }
    const int status = pclose(impl_->pipe);
    impl_->pipe = nullptr;
    if (status != 0)
      LK_ERR << "Command '" << impl_->command << "' exited with status "
             << (WIFEXITED(status) ? WEXITSTATUS(status) : status);
  }
  impl_.reset();
}

ChannelSampleSource::ChannelSampleSource(WaveSource *wave, int32 channel)
    : wave_(wave), channel_(channel) {
  LK_ASSERT(channel >= 0 && channel < wave->NumChannels());
}

int64 ChannelSampleSource::Read(float *buf, int64 max) {
  const int32 nc = wave_->NumChannels();
  if (nc == 1) return wave_->ReadFrames(buf, max);
  interleaved_.resize(static_cast<size_t>(max) * nc);
  const int64 got = wave_->ReadFrames(interleaved_.data(), max);
  for (int64 i = 0; i < got; i++) buf[i] = interleaved_[i * nc + channel_];
  return got;
}

std::string ReadRiffBytes(std::istream &is, const std::string &where) {
  char hdr[8];
  if (!is.read(hdr, 8))
    LK_ERR << "Truncated wave data in " << where << " (no RIFF header)";
  if (std::memcmp(hdr, "RIFF", 4) != 0)
    LK_ERR << "Expected a RIFF wave file in " << where << ", found bytes '"
           << std::string(hdr, 4) << "'";
  const uint32 size = ReadLe32(reinterpret_cast<unsigned char *>(hdr + 4));
  CheckReadSize("wave data in " + where + " (RIFF bytes)", int64(size) + 8);
  std::string bytes(hdr, 8);
  // In chunks, so that a header promising gigabytes allocates only what
  // actually arrives.
  const size_t kChunk = 1 << 24;
  size_t done = 0;
  while (done < size) {
    const size_t m = std::min<size_t>(kChunk, size - done);
    bytes.resize(8 + done + m);
    if (!is.read(&bytes[8 + done], m))
      LK_ERR << "Truncated wave data in " << where << ": RIFF header says "
             << int64(size) + 8 << " bytes, got " << 8 + done + is.gcount();
    done += m;
  }
  return bytes;
}

namespace {
void PutLe(std::string *s, uint32 v, int bytes) {
  for (int i = 0; i < bytes; i++) s->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
}  // namespace

void WriteWave16(std::ostream &os, float samp_freq, const MatrixF &data) {
  const int32 nc = static_cast<int32>(data.rows());
  const int64 n = data.cols();
  const uint64 data_bytes = static_cast<uint64>(n) * nc * 2;
  if (data_bytes + 36 > 0xffffffffULL)
    LK_ERR << "Audio of " << n << " samples is too long for a WAV file";
  std::string h;
  h += "RIFF";
  PutLe(&h, static_cast<uint32>(36 + data_bytes), 4);
  h += "WAVEfmt ";
  PutLe(&h, 16, 4);
  PutLe(&h, 1, 2);  // PCM
  PutLe(&h, nc, 2);
  const uint32 rate = static_cast<uint32>(samp_freq);
  PutLe(&h, rate, 4);
  PutLe(&h, rate * nc * 2, 4);
  PutLe(&h, nc * 2, 2);
  PutLe(&h, 16, 2);
  h += "data";
  PutLe(&h, static_cast<uint32>(data_bytes), 4);
  os.write(h.data(), h.size());
  std::string body;
  body.reserve(data_bytes);
  int64 clipped = 0;
  for (int64 i = 0; i < n; i++) {
    for (int32 c = 0; c < nc; c++) {
      float v = std::trunc(data(c, i));
      if (v > 32767.0f) { v = 32767.0f; clipped++; }
      if (v < -32768.0f) { v = -32768.0f; clipped++; }
      PutLe(&body, static_cast<uint32>(static_cast<int32>(v)) & 0xffff, 2);
    }
  }
  os.write(body.data(), body.size());
  if (clipped > 0) LK_WARN << "Clipped " << clipped << " samples writing wave data";
  if (!os) LK_ERR << "Error writing wave data";
}

}  // namespace lipkit

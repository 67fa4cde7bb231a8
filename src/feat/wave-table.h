// feat/wave-table.h -- tables of audio: wav.scp files (entries that are
// files, "cmd |" pipes or offsets into wave archives) and wave archives
// (Kaldi's: "key " then a RIFF/WAV file, as extract-segments writes).
// Entries are opened for streaming, one at a time; a bad entry is an error
// of that key only, so callers can warn and go on.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_FEAT_WAVE_TABLE_H_
#define LIPKIT_FEAT_WAVE_TABLE_H_

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "feat/wave-reader.h"
#include "util/kaldi-io.h"
#include "util/kaldi-table.h"

namespace lipkit {

/// Reads a wave table in order.
class SequentialWaveReader {
 public:
  /// Opens or throws (a missing or malformed scp file is fatal).
  explicit SequentialWaveReader(const std::string &rspecifier);
  bool Done() const { return done_; }
  const std::string &Key() const { return key_; }
  /// The rxfilename of the current entry (scp), or a description (ark).
  const std::string &Where() const { return where_; }
  void Next();
  /// Opens the current entry; throws lipkit::Error naming the key and file
  /// if it cannot be read.
  void OpenValue(WaveSource *wave);
  bool Close();

 private:
  void ReadArchiveEntry();
  bool script_ = false, done_ = false;
  std::string rspecifier_, key_, where_, bytes_;
  std::string entry_error_;
  std::vector<ScriptEntry> entries_;
  size_t next_ = 0;
  Input archive_;
};

/// Writes a wave archive ("ark:" or "ark,scp:"): each entry is "key " and a
/// 16-bit PCM RIFF/WAV file, as Kaldi writes them.
class WaveArchiveWriter {
 public:
  /// Opens or throws.
  explicit WaveArchiveWriter(const std::string &wspecifier);
  /// data: channels x samples in the int16 range.
  void Write(const std::string &key, float samp_freq, const MatrixF &data);
  bool Close();

 private:
  bool both_ = false, flush_ = false;
  std::string ark_name_;
  Output ark_, scp_;
};

/// Looks recordings up by key in a wav.scp (extract-segments).
class WaveScriptIndex {
 public:
  explicit WaveScriptIndex(const std::string &rspecifier);
  bool HasKey(const std::string &key) const { return index_.count(key) > 0; }
  /// Reads the whole recording into a channels x samples matrix; keeps the
  /// last one, since segments of a recording usually come together.
  const MatrixF &Value(const std::string &key, float *samp_freq);

 private:
  std::map<std::string, std::string> index_;
  std::string cached_key_;
  MatrixF cached_;
  float cached_freq_ = 0.0f;
};

}  // namespace lipkit

#endif  // LIPKIT_FEAT_WAVE_TABLE_H_

// feat/wave-table.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "feat/wave-table.h"

#include "base/log.h"
#include "util/text-utils.h"

namespace lipkit {

SequentialWaveReader::SequentialWaveReader(const std::string &rspecifier)
    : rspecifier_(rspecifier) {
  std::string filename;
  RspecifierOptions opts;
  const RspecifierType type = ClassifyRspecifier(rspecifier, &filename, &opts);
  if (type == RspecifierType::kNone)
    LK_ERR << "Invalid rspecifier '" << rspecifier
           << "' (expected e.g. scp:wav.scp or ark:wav.ark)";
  if (type == RspecifierType::kScript) {
    script_ = true;
    ReadScriptFile(filename, &entries_);
  } else {
    if (!archive_.Open(filename))
      LK_ERR << "Cannot open wave archive " << PrintableRxfilename(filename);
  }
  Next();
}

void SequentialWaveReader::Next() {
  if (script_) {
    if (next_ >= entries_.size()) {
      done_ = true;
      return;
    }
    const ScriptEntry &e = entries_[next_++];
    key_ = e.key;
    where_ = e.rxfilename + e.range;
    entry_error_.clear();
    if (!e.range.empty())
      entry_error_ = "row ranges (" + e.range + ") do not apply to audio";
    return;
  }
  ReadArchiveEntry();
}

void SequentialWaveReader::ReadArchiveEntry() {
  if (!internal::ReadArchiveKey(&archive_, &key_)) {
    done_ = true;
    return;
  }
  where_ = "wave archive " + PrintableRxfilename(archive_.filename()) +
           " at byte " + std::to_string(archive_.Position());
  // A damaged entry leaves the stream at an unknown place: fatal.
  bytes_ = ReadRiffBytes(archive_.Stream(), where_ + " (key " + key_ + ")");
}

void SequentialWaveReader::OpenValue(WaveSource *wave) {
  LK_ASSERT(!done_);
  if (!entry_error_.empty())
    LK_ERR << "Key " << key_ << ": " << entry_error_;
  try {
    if (script_)
      wave->Open(where_);
    else
      wave->OpenMemory(std::move(bytes_), where_);
  } catch (const Error &e) {
    LK_ERR << "Key " << key_ << ": " << e.message();
  }
}

bool SequentialWaveReader::Close() {
  if (!script_ && archive_.IsOpen()) return archive_.Close() == 0;
  return true;
}

WaveArchiveWriter::WaveArchiveWriter(const std::string &wspecifier) {
  std::string ark, scp;
  WspecifierOptions opts;
  const WspecifierType type = ClassifyWspecifier(wspecifier, &ark, &scp, &opts);
  if (type != WspecifierType::kArchive && type != WspecifierType::kBoth)
    LK_ERR << "Invalid wspecifier '" << wspecifier
           << "' for audio (expected ark:out.ark or ark,scp:out.ark,out.scp)";
  if (!opts.binary)
    LK_ERR << "Audio archives are binary; remove the t option from "
           << wspecifier;
  both_ = type == WspecifierType::kBoth;
  flush_ = opts.flush;
  ark_name_ = ark;
  if (both_ && ClassifyWxfilename(ark) != OutputType::kFile)
    LK_ERR << "In " << wspecifier << ": the archive of ark,scp must be a file";
  if (!ark_.Open(ark, true, false))
    LK_ERR << "Cannot open " << PrintableWxfilename(ark) << " for writing";
  if (both_ && !scp_.Open(scp, false, false))
    LK_ERR << "Cannot open " << PrintableWxfilename(scp) << " for writing";
}

void WaveArchiveWriter::Write(const std::string &key, float samp_freq,
                              const MatrixF &data) {
  if (!IsToken(key))
    LK_ERR << "Invalid key '" << key
           << "' (keys must be non-empty and contain no whitespace)";
  std::ostream &os = ark_.Stream();
  os << key << ' ';
  const int64 offset = ark_.Position();
  WriteWave16(os, samp_freq, data);
  if (both_) scp_.Stream() << key << ' ' << ark_name_ << ':' << offset << '\n';
  if (flush_) os.flush();
  if (os.fail())
    LK_ERR << "Write error on " << PrintableWxfilename(ark_name_)
           << " while writing key '" << key << "'";
}

bool WaveArchiveWriter::Close() {
  bool ok = true;
  if (ark_.IsOpen() && !ark_.Close()) ok = false;
  if (scp_.IsOpen() && !scp_.Close()) ok = false;
  return ok;
}

WaveScriptIndex::WaveScriptIndex(const std::string &rspecifier) {
  std::string filename;
  RspecifierOptions opts;
  if (ClassifyRspecifier(rspecifier, &filename, &opts) != RspecifierType::kScript)
    LK_ERR << "Expected a script rspecifier (scp:wav.scp) for random access "
              "to recordings, got '" << rspecifier << "'";
  std::vector<ScriptEntry> entries;
  ReadScriptFile(filename, &entries);
  for (const ScriptEntry &e : entries) index_[e.key] = e.rxfilename;
}

const MatrixF &WaveScriptIndex::Value(const std::string &key,
                                      float *samp_freq) {
  if (key != cached_key_) {
    auto it = index_.find(key);
    if (it == index_.end()) LK_ERR << "No recording " << key << " in the scp";
    cached_key_.clear();
    WaveSource wave;
    wave.Open(it->second);
    wave.ReadAll(&cached_);
    cached_freq_ = wave.SampFreq();
    wave.Close();
    cached_key_ = key;
  }
  *samp_freq = cached_freq_;
  return cached_;
}

}  // namespace lipkit

// util/kaldi-table.h -- Kaldi tables: archives and scripts of keyed objects.
//
// rspecifier (reading):  ark:file   scp:file   with options before the colon,
//   e.g. "ark,s,cs:-", "scp,p:feats.scp".  Options: o (each key asked once),
//   s (archive sorted by key), cs (keys asked in sorted order), p
//   (permissive: skip objects that cannot be read), t/b accepted and ignored
//   (the mode is read from each object), bg accepted (no background thread).
// wspecifier (writing):  ark:file   scp:file   ark,scp:file.ark,file.scp
//   Options: t (text), b (binary, default), f (flush after each object),
//   nf (no flush), p (permissive: scp-only writer skips keys not in the scp).
// Filenames are rxfilenames / wxfilenames (see kaldi-io.h).  Entries of a
// script file are "key rxfilename", where the rxfilename may end in a
// range: "foo.ark:123[0:9]" (rows 0..9) or "[0:9,2:5]" (rows and columns).
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_UTIL_KALDI_TABLE_H_
#define LIPKIT_UTIL_KALDI_TABLE_H_

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "base/log.h"
#include "util/kaldi-holder.h"
#include "util/kaldi-io.h"

namespace lipkit {

enum class RspecifierType { kNone, kArchive, kScript };
enum class WspecifierType { kNone, kArchive, kScript, kBoth };

struct RspecifierOptions {
  bool once = false;
  bool sorted = false;
  bool called_sorted = false;
  bool permissive = false;
};

struct WspecifierOptions {
  bool binary = true;
  bool flush = false;
  bool permissive = false;
};

/// Parses an rspecifier; kNone if malformed (unknown option, no colon).
RspecifierType ClassifyRspecifier(const std::string &rspecifier,
                                  std::string *rxfilename,
                                  RspecifierOptions *opts);
/// Parses a wspecifier; for kBoth the archive comes first in the filenames.
WspecifierType ClassifyWspecifier(const std::string &wspecifier,
                                  std::string *ark_wxfilename,
                                  std::string *scp_wxfilename,
                                  WspecifierOptions *opts);

/// One line of a script file.
struct ScriptEntry {
  std::string key;
  std::string rxfilename;  // without the range
  std::string range;       // "" or e.g. "[0:9]"
};
/// Splits "file.ark:12[0:9]" into "file.ark:12" and "[0:9]".
void SplitRange(const std::string &entry, std::string *rxfilename,
                std::string *range);
/// Reads a whole script file; throws naming the file and line on errors.
void ReadScriptFile(const std::string &rxfilename,
                    std::vector<ScriptEntry> *entries);

namespace internal {
/// Reads "key " at the start of an archive entry; false at a clean end of
/// file.  Throws (naming the archive and byte offset) on a malformed key.
bool ReadArchiveKey(Input *input, std::string *key);
std::string DescribeArchivePos(const Input &input);
}  // namespace internal

/// Reads a table in order.  Errors in the archive or a script entry throw
/// lipkit::Error naming the file, the key and the byte offset, unless the
/// rspecifier has the "p" option, in which case reading stops (archive) or
/// skips the entry (script) and Close() returns false.
template <class Holder>
class SequentialTableReader {
 public:
  typedef typename Holder::T T;
  SequentialTableReader() {}
  /// Opens or throws.
  explicit SequentialTableReader(const std::string &rspecifier) {
    if (!Open(rspecifier))
      LK_ERR << "Error opening table for reading: " << rspecifier;
  }
  bool Open(const std::string &rspecifier);
  bool IsOpen() const { return open_; }
  /// True when there are no more objects.
  bool Done() const { return done_; }
  const std::string &Key() const { return key_; }
  /// The current object; valid until Next().
  T &Value() { return holder_.Value(); }
  void Next();
  /// Closes; false if reading ended by an error (permissive mode) or a
  /// pipe command failed.
  bool Close();
  ~SequentialTableReader() {
    if (open_) Close();
  }

 private:
  void ReadNextArchive();
  void ReadNextScript();
  bool ReadScriptEntry(const ScriptEntry &e);

  bool open_ = false, done_ = true, error_ = false, script_ = false;
  std::string rspecifier_, filename_, key_;
  RspecifierOptions opts_;
  Input input_;                       // the archive, or the script file
  std::vector<ScriptEntry> entries_;  // script mode
  size_t next_entry_ = 0;
  Input data_;                        // script mode: the current data file
  std::string data_file_;
  Holder holder_;
};

/// Looks objects up by key.  A script is indexed at Open(); an archive is
/// read lazily, keeping what it has read (with "s" it stops as soon as it
/// passes the key; with "cs" it also forgets objects before the key).
template <class Holder>
class RandomAccessTableReader {
 public:
  typedef typename Holder::T T;
  RandomAccessTableReader() {}
  explicit RandomAccessTableReader(const std::string &rspecifier) {
    if (!Open(rspecifier))
      LK_ERR << "Error opening table for reading: " << rspecifier;
  }
  bool Open(const std::string &rspecifier);
  bool IsOpen() const { return open_; }
  bool HasKey(const std::string &key);
  /// The object for key; throws if absent.  Valid until the next call.
  const T &Value(const std::string &key);
  bool Close();

 private:
  bool ReadArchiveUntil(const std::string &key);
  bool LoadScriptEntry(const std::string &key);

  bool open_ = false, script_ = false, archive_done_ = false,
       error_ = false;
  std::string rspecifier_, filename_;
  RspecifierOptions opts_;
  Input input_;
  std::map<std::string, std::unique_ptr<Holder>> objects_;
  std::string last_key_;  // sorted archives: the last key read
  std::map<std::string, ScriptEntry> index_;
  Input data_;
  std::string data_file_;
  std::string cached_key_;
  Holder cached_;
};

/// Writes a table.  Write() throws on a write error or bad key; Close()
/// returns false if anything failed (a pipe's exit status included).
template <class Holder>
class TableWriter {
 public:
  typedef typename Holder::T T;
  TableWriter() {}
  explicit TableWriter(const std::string &wspecifier) {
    if (!Open(wspecifier))
      LK_ERR << "Error opening table for writing: " << wspecifier;
  }
  bool Open(const std::string &wspecifier);
  bool IsOpen() const { return open_; }
  void Write(const std::string &key, const T &value);
  void Flush();
  bool Close();
  ~TableWriter() {
    if (open_ && !Close())
      LK_WARN << "Error closing table " << wspecifier_;
  }

 private:
  bool open_ = false;
  WspecifierType type_ = WspecifierType::kNone;
  WspecifierOptions opts_;
  std::string wspecifier_, ark_name_, scp_name_;
  Output ark_, scp_;
  std::map<std::string, std::string> script_targets_;  // scp-only writer
};

}  // namespace lipkit

#include "util/kaldi-table-inl.h"

#endif  // LIPKIT_UTIL_KALDI_TABLE_H_

// util/kaldi-table-inl.h -- template implementation of the table classes.
// Included only by kaldi-table.h.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_UTIL_KALDI_TABLE_INL_H_
#define LIPKIT_UTIL_KALDI_TABLE_INL_H_

#include <string>

#include "util/text-utils.h"

namespace lipkit {

namespace internal {
/// Opens (or reuses, seeking) the data file of a script entry.
void OpenScriptData(const ScriptEntry &e, Input *data, std::string *data_file);
}  // namespace internal

// ------------------------------------------------- SequentialTableReader

template <class Holder>
bool SequentialTableReader<Holder>::Open(const std::string &rspecifier) {
  if (open_) Close();
  rspecifier_ = rspecifier;
  RspecifierType type = ClassifyRspecifier(rspecifier, &filename_, &opts_);
  if (type == RspecifierType::kNone) {
    LK_WARN << "Invalid rspecifier '" << rspecifier
            << "' (expected e.g. ark:file.ark, scp:file.scp, ark,t:-)";
    return false;
  }
  script_ = (type == RspecifierType::kScript);
  error_ = false;
  done_ = false;
  if (script_) {
    try {
      ReadScriptFile(filename_, &entries_);
    } catch (const Error &e) {
      LK_WARN << e.message();
      return false;
    }
    next_entry_ = 0;
    open_ = true;
    ReadNextScript();
  } else {
    if (!input_.Open(filename_)) return false;
    open_ = true;
    ReadNextArchive();
  }
  return true;
}

template <class Holder>
void SequentialTableReader<Holder>::Next() {
  if (!open_ || done_) LK_ERR << "Next() called on a finished table reader";
  if (script_)
    ReadNextScript();
  else
    ReadNextArchive();
}

template <class Holder>
void SequentialTableReader<Holder>::ReadNextArchive() {
  std::string key;
  bool got;
  try {
    got = internal::ReadArchiveKey(&input_, &key);
  } catch (const Error &e) {
    if (!opts_.permissive) throw;
    LK_WARN << e.message();
    error_ = true;
    done_ = true;
    return;
  }
  if (!got) {
    done_ = true;
    return;
  }
  int64 start = input_.Position();
  try {
    holder_.Read(input_.Stream());
  } catch (const Error &e) {
    std::string msg = "Failed to read the object for key '" + key +
                      "' in archive " + PrintableRxfilename(filename_) +
                      " (object at byte offset " + std::to_string(start) +
                      ", stopped at byte " +
                      std::to_string(input_.Position()) + "): " + e.message();
    if (!opts_.permissive) LK_ERR << msg;
    LK_WARN << msg;
    error_ = true;
    done_ = true;
    return;
  }
  key_ = key;
}

template <class Holder>
bool SequentialTableReader<Holder>::ReadScriptEntry(const ScriptEntry &e) {
  try {
    internal::OpenScriptData(e, &data_, &data_file_);
    if (e.range.empty()) {
      holder_.Read(data_.Stream());
    } else {
      Holder whole;
      whole.Read(data_.Stream());
      Holder::ExtractRange(whole.Value(), e.range, &holder_.Value());
    }
  } catch (const Error &err) {
    std::string msg = "Failed to read the object for key '" + e.key +
                      "' from " + e.rxfilename + e.range + " (listed in " +
                      PrintableRxfilename(filename_) +
                      "): " + err.message();
    if (!opts_.permissive) LK_ERR << msg;
    LK_WARN << msg;
    error_ = true;
    return false;
  }
  return true;
}

template <class Holder>
void SequentialTableReader<Holder>::ReadNextScript() {
  while (next_entry_ < entries_.size()) {
    const ScriptEntry &e = entries_[next_entry_++];
    if (ReadScriptEntry(e)) {
      key_ = e.key;
      return;
    }
  }
  done_ = true;
}

template <class Holder>
bool SequentialTableReader<Holder>::Close() {
  if (!open_) return true;
  bool ok = !error_;
  int32 status = input_.IsOpen() ? input_.Close() : 0;
  if (status != 0) {
    LK_WARN << "Command " << filename_ << " exited with status " << status;
    ok = false;
  }
  if (data_.IsOpen()) data_.Close();
  data_file_.clear();
  entries_.clear();
  open_ = false;
  done_ = true;
  return ok;
}

// ----------------------------------------------- RandomAccessTableReader

template <class Holder>
bool RandomAccessTableReader<Holder>::Open(const std::string &rspecifier) {
  if (open_) Close();
  rspecifier_ = rspecifier;
  RspecifierType type = ClassifyRspecifier(rspecifier, &filename_, &opts_);
  if (type == RspecifierType::kNone) {
    LK_WARN << "Invalid rspecifier '" << rspecifier << "'";
    return false;
  }
  script_ = (type == RspecifierType::kScript);
  error_ = false;
  archive_done_ = false;
  objects_.clear();
  index_.clear();
  last_key_.clear();
  cached_key_.clear();
  if (script_) {
    std::vector<ScriptEntry> entries;
    try {
      ReadScriptFile(filename_, &entries);
    } catch (const Error &e) {
      LK_WARN << e.message();
      return false;
    }
    for (const ScriptEntry &e : entries) {
      if (!index_.emplace(e.key, e).second) {
        LK_WARN << "Duplicate key '" << e.key << "' in script file "
                << PrintableRxfilename(filename_);
        return false;
      }
    }
  } else {
    if (!input_.Open(filename_)) return false;
  }
  open_ = true;
  return true;
}

template <class Holder>
bool RandomAccessTableReader<Holder>::LoadScriptEntry(const std::string &key) {
  if (cached_key_ == key && !key.empty()) return true;
  auto it = index_.find(key);
  if (it == index_.end()) return false;
  const ScriptEntry &e = it->second;
  try {
    internal::OpenScriptData(e, &data_, &data_file_);
    if (e.range.empty()) {
      cached_.Read(data_.Stream());
    } else {
      Holder whole;
      whole.Read(data_.Stream());
      Holder::ExtractRange(whole.Value(), e.range, &cached_.Value());
    }
  } catch (const Error &err) {
    cached_key_.clear();
    std::string msg = "Failed to read the object for key '" + key + "' from " +
                      e.rxfilename + e.range + " (listed in " +
                      PrintableRxfilename(filename_) + "): " + err.message();
    if (!opts_.permissive) LK_ERR << msg;
    LK_WARN << msg;
    return false;
  }
  cached_key_ = key;
  return true;
}

template <class Holder>
bool RandomAccessTableReader<Holder>::ReadArchiveUntil(const std::string &key) {
  while (!archive_done_) {
    std::string k;
    bool got;
    try {
      got = internal::ReadArchiveKey(&input_, &k);
    } catch (const Error &e) {
      if (!opts_.permissive) throw;
      LK_WARN << e.message();
      error_ = true;
      archive_done_ = true;
      return false;
    }
    if (!got) {
      archive_done_ = true;
      return false;
    }
    int64 start = input_.Position();
    std::unique_ptr<Holder> h(new Holder);
    try {
      h->Read(input_.Stream());
    } catch (const Error &e) {
      std::string msg = "Failed to read the object for key '" + k +
                        "' in archive " + PrintableRxfilename(filename_) +
                        " (object at byte offset " + std::to_string(start) +
                        "): " + e.message();
      if (!opts_.permissive) LK_ERR << msg;
      LK_WARN << msg;
      error_ = true;
      archive_done_ = true;
      return false;
    }
    if (opts_.sorted && !last_key_.empty() && k <= last_key_)
      LK_ERR << "Archive " << PrintableRxfilename(filename_)
             << " was opened as sorted (s) but key '" << k
             << "' comes after '" << last_key_ << "'";
    if (objects_.count(k))
      LK_ERR << "Duplicate key '" << k << "' in archive "
             << PrintableRxfilename(filename_);
    last_key_ = k;
    objects_[k] = std::move(h);
    if (k == key) return true;
    if (opts_.sorted && k > key) return false;
  }
  return false;
}

template <class Holder>
bool RandomAccessTableReader<Holder>::HasKey(const std::string &key) {
  if (!open_) LK_ERR << "HasKey() called on a table that is not open";
  if (script_) {
    if (!index_.count(key)) return false;
    if (opts_.permissive) return LoadScriptEntry(key);
    return true;
  }
  if (opts_.called_sorted) {
    // Keys are asked in sorted order: drop everything before this key.
    objects_.erase(objects_.begin(), objects_.lower_bound(key));
  }
  if (objects_.count(key)) return true;
  if (archive_done_) return false;
  if (opts_.sorted && !last_key_.empty() && key < last_key_) return false;
  return ReadArchiveUntil(key);
}

template <class Holder>
const typename Holder::T &RandomAccessTableReader<Holder>::Value(
    const std::string &key) {
  if (script_) {
    if (!index_.count(key))
      LK_ERR << "No key '" << key << "' in table " << rspecifier_;
    if (!LoadScriptEntry(key))
      LK_ERR << "Could not read key '" << key << "' from table "
             << rspecifier_;
    return cached_.Value();
  }
  if (!HasKey(key))
    LK_ERR << "No key '" << key << "' in table " << rspecifier_;
  return objects_[key]->Value();
}

template <class Holder>
bool RandomAccessTableReader<Holder>::Close() {
  if (!open_) return true;
  bool ok = !error_;
  if (input_.IsOpen()) {
    // An archive read only in part: do not wait on a pipe that is blocked
    // writing the rest; its exit status is not meaningful then.
    int32 status = input_.Close();
    if (status != 0 && archive_done_) {
      LK_WARN << "Command " << filename_ << " exited with status " << status;
      ok = false;
    }
  }
  if (data_.IsOpen()) data_.Close();
  objects_.clear();
  index_.clear();
  open_ = false;
  return ok;
}

// ------------------------------------------------------------ TableWriter

template <class Holder>
bool TableWriter<Holder>::Open(const std::string &wspecifier) {
  if (open_ && !Close()) LK_WARN << "Error closing table " << wspecifier_;
  wspecifier_ = wspecifier;
  type_ = ClassifyWspecifier(wspecifier, &ark_name_, &scp_name_, &opts_);
  switch (type_) {
    case WspecifierType::kNone:
      LK_WARN << "Invalid wspecifier '" << wspecifier
              << "' (expected e.g. ark:out.ark, ark,t:-, "
                 "ark,scp:out.ark,out.scp)";
      return false;
    case WspecifierType::kArchive:
      if (!ark_.Open(ark_name_, opts_.binary, false)) return false;
      break;
    case WspecifierType::kBoth:
      if (ClassifyWxfilename(ark_name_) != OutputType::kFile) {
        LK_WARN << "In " << wspecifier
                << ": the archive of ark,scp must be a file (the script "
                   "records byte offsets in it)";
        return false;
      }
      if (ark_name_.size() > 3 &&
          ark_name_.compare(ark_name_.size() - 3, 3, ".gz") == 0) {
        LK_WARN << "In " << wspecifier
                << ": a gzip archive cannot be indexed by byte offsets";
        return false;
      }
      if (!ark_.Open(ark_name_, opts_.binary, false)) return false;
      if (!scp_.Open(scp_name_, false, false)) return false;
      break;
    case WspecifierType::kScript: {
      std::vector<ScriptEntry> entries;
      try {
        ReadScriptFile(scp_name_, &entries);
      } catch (const Error &e) {
        LK_WARN << e.message();
        return false;
      }
      script_targets_.clear();
      for (const ScriptEntry &e : entries)
        script_targets_[e.key] = e.rxfilename;
      break;
    }
  }
  open_ = true;
  return true;
}

template <class Holder>
void TableWriter<Holder>::Write(const std::string &key, const T &value) {
  if (!open_) LK_ERR << "Write() called on a table writer that is not open";
  if (!IsToken(key))
    LK_ERR << "Invalid key '" << key << "' for table " << wspecifier_
           << " (keys must be non-empty and contain no whitespace)";
  if (type_ == WspecifierType::kScript) {
    auto it = script_targets_.find(key);
    if (it == script_targets_.end()) {
      if (opts_.permissive) {
        LK_WARN << "Key '" << key << "' not in script " << scp_name_
                << "; not writing it";
        return;
      }
      LK_ERR << "Key '" << key << "' not in script " << scp_name_;
    }
    Output out(it->second, opts_.binary, false);
    Holder::Write(out.Stream(), opts_.binary, value);
    if (!out.Close())
      LK_ERR << "Failed to write key '" << key << "' to " << it->second;
    return;
  }
  std::ostream &os = ark_.Stream();
  os << key << ' ';
  int64 offset = ark_.Position();
  try {
    Holder::Write(os, opts_.binary, value);
  } catch (const Error &e) {
    LK_ERR << "Failed to write key '" << key << "' to "
           << PrintableWxfilename(ark_name_) << ": " << e.message();
  }
  if (opts_.flush) os.flush();
  if (os.fail())
    LK_ERR << "Write error on " << PrintableWxfilename(ark_name_)
           << " while writing key '" << key << "' (disk full or closed pipe?)";
  if (type_ == WspecifierType::kBoth) {
    std::ostream &s = scp_.Stream();
    s << key << ' ' << ark_name_ << ':' << offset << '\n';
    if (opts_.flush) s.flush();
    if (s.fail())
      LK_ERR << "Write error on " << scp_name_ << " while writing key '" << key
             << "'";
  }
}

template <class Holder>
void TableWriter<Holder>::Flush() {
  if (ark_.IsOpen()) ark_.Stream().flush();
  if (scp_.IsOpen()) scp_.Stream().flush();
}

template <class Holder>
bool TableWriter<Holder>::Close() {
  if (!open_) return true;
  bool ok = true;
  if (ark_.IsOpen() && !ark_.Close()) ok = false;
  if (scp_.IsOpen() && !scp_.Close()) ok = false;
  open_ = false;
  return ok;
}

}  // namespace lipkit

#endif  // LIPKIT_UTIL_KALDI_TABLE_INL_H_

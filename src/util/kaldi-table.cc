// util/kaldi-table.cc -- specifier parsing and script files.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "util/kaldi-table.h"

#include <cctype>

#include "util/text-utils.h"

namespace lipkit {

RspecifierType ClassifyRspecifier(const std::string &spec,
                                  std::string *rxfilename,
                                  RspecifierOptions *opts) {
  RspecifierOptions o;
  size_t colon = spec.find(':');
  if (colon == std::string::npos) return RspecifierType::kNone;
  std::string before = spec.substr(0, colon);
  std::vector<std::string> parts;
  SplitStringToVector(before, ",", false, &parts);
  RspecifierType type = RspecifierType::kNone;
  for (const std::string &p : parts) {
    if (p == "ark") {
      if (type != RspecifierType::kNone) return RspecifierType::kNone;
      type = RspecifierType::kArchive;
    } else if (p == "scp") {
      if (type != RspecifierType::kNone) return RspecifierType::kNone;
      type = RspecifierType::kScript;
    } else if (p == "o") {
      o.once = true;
    } else if (p == "no") {
      o.once = false;
    } else if (p == "s") {
      o.sorted = true;
    } else if (p == "ns") {
      o.sorted = false;
    } else if (p == "cs") {
      o.called_sorted = true;
    } else if (p == "ncs") {
      o.called_sorted = false;
    } else if (p == "p") {
      o.permissive = true;
    } else if (p == "np") {
      o.permissive = false;
    } else if (p == "t" || p == "b" || p == "bg") {
      // The mode is read from each object's header; bg is accepted (reads
      // are already buffered) for compatibility with Kaldi command lines.
    } else {
      return RspecifierType::kNone;
    }
  }
  if (type == RspecifierType::kNone) return type;
  *rxfilename = spec.substr(colon + 1);
  if (ClassifyRxfilename(*rxfilename) == InputType::kNone)
    return RspecifierType::kNone;
  if (type == RspecifierType::kScript &&
      ClassifyRxfilename(*rxfilename) == InputType::kOffsetFile)
    return RspecifierType::kNone;
  if (opts) *opts = o;
  return type;
}

WspecifierType ClassifyWspecifier(const std::string &spec,
                                  std::string *ark_wxfilename,
                                  std::string *scp_wxfilename,
                                  WspecifierOptions *opts) {
  WspecifierOptions o;
  size_t colon = spec.find(':');
  if (colon == std::string::npos) return WspecifierType::kNone;
  std::vector<std::string> parts;
  SplitStringToVector(spec.substr(0, colon), ",", false, &parts);
  bool ark = false, scp = false;
  for (const std::string &p : parts) {
    if (p == "ark") {
      if (ark) return WspecifierType::kNone;
      ark = true;
    } else if (p == "scp") {
      if (scp) return WspecifierType::kNone;
      scp = true;
    } else if (p == "t") {
      o.binary = false;
    } else if (p == "b") {
      o.binary = true;
    } else if (p == "f") {
      o.flush = true;
    } else if (p == "nf") {
      o.flush = false;
    } else if (p == "p") {
      o.permissive = true;
    } else {
      return WspecifierType::kNone;
    }
  }
  std::string after = spec.substr(colon + 1);
  WspecifierType type;
  if (ark && scp) {
    std::vector<std::string> names;
    SplitStringToVector(after, ",", false, &names);
    if (names.size() != 2) return WspecifierType::kNone;
    *ark_wxfilename = names[0];
    *scp_wxfilename = names[1];
    if (ClassifyWxfilename(names[0]) == OutputType::kNone ||
        ClassifyWxfilename(names[1]) == OutputType::kNone)
      return WspecifierType::kNone;
    type = WspecifierType::kBoth;
  } else if (ark) {
    *ark_wxfilename = after;
    if (ClassifyWxfilename(after) == OutputType::kNone)
      return WspecifierType::kNone;
    type = WspecifierType::kArchive;
  } else if (scp) {
    *scp_wxfilename = after;
    if (ClassifyRxfilename(after) == InputType::kNone)
      return WspecifierType::kNone;
    type = WspecifierType::kScript;
  } else {
    return WspecifierType::kNone;
  }
  if (opts) *opts = o;
  return type;
}

void SplitRange(const std::string &entry, std::string *rxfilename,
                std::string *range) {
  range->clear();
  *rxfilename = entry;
  if (!entry.empty() && entry.back() == ']') {
    size_t open = entry.rfind('[');
    if (open != std::string::npos && open > 0) {
      *range = entry.substr(open);
      *rxfilename = entry.substr(0, open);
    }
  }
}

void ReadScriptFile(const std::string &rxfilename,
                    std::vector<ScriptEntry> *entries) {
  Input in(rxfilename);
  entries->clear();
  std::string line;
  int64 lineno = 0;
  std::istream &is = in.Stream();
  while (std::getline(is, line)) {
    ++lineno;
    std::string key, rest;
    SplitFirstToken(line, &key, &rest);
    if (key.empty() && rest.empty()) continue;
    if (rest.empty())
      LK_ERR << "Bad line " << lineno << " in script file "
             << PrintableRxfilename(rxfilename) << ": '" << line
             << "' (expected: key rxfilename)";
    ScriptEntry e;
    e.key = key;
    SplitRange(rest, &e.rxfilename, &e.range);
    if (ClassifyRxfilename(e.rxfilename) == InputType::kNone)
      LK_ERR << "Bad filename '" << rest << "' on line " << lineno
             << " of script file " << PrintableRxfilename(rxfilename);
    entries->push_back(e);
  }
  if (is.bad())
    LK_ERR << "Error reading script file " << PrintableRxfilename(rxfilename);
  int32 status = in.Close();
  if (status != 0)
    LK_ERR << "Command producing script file " << rxfilename
           << " exited with status " << status;
}

namespace internal {

std::string DescribeArchivePos(const Input &input) {
  return PrintableRxfilename(input.filename()) + " at byte offset " +
         std::to_string(input.Position());
}

bool ReadArchiveKey(Input *input, std::string *key) {
  std::istream &is = input->Stream();
  std::streambuf *sb = is.rdbuf();
  // Skip whitespace between objects.
  int c;
  while ((c = sb->sgetc()) != std::char_traits<char>::eof() &&
         std::isspace(static_cast<unsigned char>(c)))
    sb->sbumpc();
  if (c == std::char_traits<char>::eof()) return false;
  int64 start = input->Position();
  key->clear();
  while ((c = sb->sgetc()) != std::char_traits<char>::eof() &&
         !std::isspace(static_cast<unsigned char>(c))) {
    if (!std::isprint(static_cast<unsigned char>(c)))
      LK_ERR << "Invalid archive " << PrintableRxfilename(input->filename())
             << ": non-printable byte 0x" << std::hex << c << std::dec
             << " in a key starting at byte offset " << start
             << " (is this a binary file that is not an archive?)";
    key->push_back(static_cast<char>(c));
    sb->sbumpc();
    if (key->size() > 4096)
      LK_ERR << "Invalid archive " << PrintableRxfilename(input->filename())
             << ": key at byte offset " << start << " is over 4096 bytes";
  }
  if (c == std::char_traits<char>::eof())
    LK_ERR << "Truncated archive " << PrintableRxfilename(input->filename())
           << ": end of file right after key '" << *key << "' at byte offset "
           << start;
  // Kaldi writes one space after the key; accept a tab (consumed) and a
  // newline (left for the object, e.g. an empty text vector).
  if (c == ' ' || c == '\t') sb->sbumpc();
  // Every object has at least one byte (a text object ends with a newline).
  if (sb->sgetc() == std::char_traits<char>::eof())
    LK_ERR << "Truncated archive " << PrintableRxfilename(input->filename())
           << ": end of file after key '" << *key << "' at byte offset "
           << start << ", before its object";
  return true;
}

}  // namespace internal
}  // namespace lipkit

namespace lipkit {
namespace internal {

void OpenScriptData(const ScriptEntry &e, Input *data, std::string *data_file) {
  std::string file;
  int64 offset = 0;
  InputType type = ClassifyRxfilename(e.rxfilename);
  if (type == InputType::kOffsetFile) {
    SplitOffsetFilename(e.rxfilename, &file, &offset);
  } else {
    file = e.rxfilename;
  }
  bool seekable = (type == InputType::kFile || type == InputType::kOffsetFile);
  if (seekable && data->IsOpen() && *data_file == file) {
    // Same file as the previous entry (the usual feats.scp): seek instead
    // of reopening.
    if (data->Seek(offset)) return;
  }
  if (data->IsOpen()) data->Close();
  data_file->clear();
  if (!data->Open(e.rxfilename))
    LK_ERR << "cannot open " << PrintableRxfilename(e.rxfilename);
  if (seekable) *data_file = file;
}

}  // namespace internal
}  // namespace lipkit

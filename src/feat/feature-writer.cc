// feat/feature-writer.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "feat/feature-writer.h"

#include <cstring>

#include "base/log.h"
#include "util/text-utils.h"

namespace lipkit {

namespace {
void PutInt32(std::ostream &os, int32 v) {
  // Kaldi's binary int32: a size byte, then little-endian bytes.
  char b[5];
  b[0] = 4;
  std::memcpy(b + 1, &v, 4);
  os.write(b, 5);
}
}  // namespace

FeatureWriter::FeatureWriter(const std::string &wspecifier)
    : wspecifier_(wspecifier) {
  std::string ark, scp;
  WspecifierOptions opts;
  const WspecifierType type = ClassifyWspecifier(wspecifier, &ark, &scp, &opts);
  if (type == WspecifierType::kNone)
    LK_ERR << "Invalid wspecifier '" << wspecifier
           << "' (expected e.g. ark:feats.ark or ark,scp:feats.ark,feats.scp)";
  flush_ = opts.flush;
  if ((type == WspecifierType::kArchive || type == WspecifierType::kBoth) &&
      opts.binary) {
    streaming_ = true;
    both_ = type == WspecifierType::kBoth;
    ark_name_ = ark;
    if (both_ && ClassifyWxfilename(ark) != OutputType::kFile)
      LK_ERR << "In " << wspecifier
             << ": the archive of ark,scp must be a file (the script records "
                "byte offsets in it)";
    if (!ark_.Open(ark, true, false))
      LK_ERR << "Cannot open " << PrintableWxfilename(ark) << " for writing";
    if (both_ && !scp_.Open(scp, false, false))
      LK_ERR << "Cannot open " << PrintableWxfilename(scp) << " for writing";
  } else if (!table_.Open(wspecifier)) {
    LK_ERR << "Cannot open table " << wspecifier << " for writing";
  }
}

FeatureWriter::~FeatureWriter() {
  if ((streaming_ && ark_.IsOpen()) || table_.IsOpen()) Close();
}

void FeatureWriter::Begin(const std::string &key, int64 num_rows,
                          int32 num_cols) {
  LK_ASSERT(!in_matrix_);
  if (!IsToken(key))
    LK_ERR << "Invalid key '" << key << "' for table " << wspecifier_
           << " (keys must be non-empty and contain no whitespace)";
  if (num_rows > INT32_MAX)
    LK_ERR << "Utterance " << key << " has " << num_rows
           << " frames, more than a Kaldi matrix holds";
  key_ = key;
  rows_ = num_rows;
  cols_ = num_cols;
  rows_done_ = 0;
  if (!streaming_ || num_rows < 0) {
    buffer_.resize(num_rows < 0 ? 0 : num_rows, num_cols);
    return;
  }
  in_matrix_ = true;
  std::ostream &os = ark_.Stream();
  os << key << ' ';
  const int64 offset = ark_.Position();
  os.write("\0B", 2);
  os.write("FM ", 3);
  // Kaldi writes an empty matrix as 0 x 0.
  PutInt32(os, static_cast<int32>(num_rows));
  PutInt32(os, num_rows == 0 ? 0 : num_cols);
  if (both_) scp_.Stream() << key << ' ' << ark_name_ << ':' << offset << '\n';
}

void FeatureWriter::AddRow(const float *row) {
  if (in_matrix_) {
    if (rows_done_ >= rows_)
      LK_ERR << "More than the " << rows_ << " promised rows for " << key_;
    ark_.Stream().write(reinterpret_cast<const char *>(row),
                        sizeof(float) * cols_);
  } else if (rows_ < 0) {
    if (rows_done_ == buffer_.rows())
      buffer_.conservativeResize(std::max<int64>(64, 2 * buffer_.rows()), cols_);
    std::memcpy(buffer_.row(rows_done_).data(), row, sizeof(float) * cols_);
  } else {
    if (rows_done_ >= rows_)
      LK_ERR << "More than the " << rows_ << " promised rows for " << key_;
    std::memcpy(buffer_.row(rows_done_).data(), row, sizeof(float) * cols_);
  }
  rows_done_++;
}

void FeatureWriter::End() {
  if (in_matrix_) {
    in_matrix_ = false;
    if (rows_done_ != rows_)
      LK_ERR << "Wrote " << rows_done_ << " rows of " << rows_ << " for "
             << key_ << "; archive " << ark_name_ << " is unusable";
    std::ostream &os = ark_.Stream();
    if (flush_) {
      os.flush();
      if (both_) scp_.Stream().flush();
    }
    if (os.fail())
      LK_ERR << "Write error on " << PrintableWxfilename(ark_name_)
             << " while writing key '" << key_
             << "' (disk full or closed pipe?)";
    return;
  }
  if (rows_ < 0) buffer_.conservativeResize(rows_done_, cols_);
  else if (rows_done_ != rows_)
    LK_ERR << "Got " << rows_done_ << " rows of " << rows_ << " for " << key_;
  Write(key_, buffer_);
  buffer_.resize(0, 0);
}

void FeatureWriter::Write(const std::string &key, const MatrixF &m) {
  if (!streaming_) {
    table_.Write(key, m);
    return;
  }
  Begin(key, m.rows(), static_cast<int32>(m.cols()));
  if (m.rows() > 0)
    ark_.Stream().write(reinterpret_cast<const char *>(m.data()),
                        sizeof(float) * m.size());
  rows_done_ = m.rows();
  End();
}

bool FeatureWriter::Close() {
  if (!streaming_) return table_.Close();
  bool ok = true;
  if (ark_.IsOpen() && !ark_.Close()) ok = false;
  if (scp_.IsOpen() && !scp_.Close()) ok = false;
  return ok;
}

}  // namespace lipkit

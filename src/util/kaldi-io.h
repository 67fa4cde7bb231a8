// util/kaldi-io.h -- opening Kaldi-style extended filenames.
//
// An rxfilename (for reading) is one of
//   "-" or ""            standard input
//   "some command |"     the standard output of a shell command
//   "file.ark:1234"      a file, positioned at byte offset 1234
//   "path"               a file; "path.gz" is decompressed on the fly (zlib)
// A wxfilename (for writing) is one of
//   "-" or ""            standard output
//   "| some command"     the standard input of a shell command
//   "path"               a file; "path.gz" is gzip-compressed on the fly
//
// Streams are buffered by FdStreambuf over a raw file descriptor: large
// block reads and writes bypass the buffer, so copying archives runs near the
// speed of cat.  Output errors (disk full, closed pipe) are detected, and the
// exit status of pipe commands is checked on Close().
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_UTIL_KALDI_IO_H_
#define LIPKIT_UTIL_KALDI_IO_H_

#include <cstdio>
#include <istream>
#include <memory>
#include <ostream>
#include <streambuf>
#include <functional>
#include <string>

#include "base/types.h"

struct gzFile_s;  // zlib's gzFile, kept out of this header

namespace lipkit {

enum class InputType { kNone, kFile, kStandard, kOffsetFile, kPipe };
enum class OutputType { kNone, kFile, kStandard, kPipe };

/// Classifies an rxfilename; kNone if it is malformed (e.g. "| cmd").
InputType ClassifyRxfilename(const std::string &rxfilename);
/// Classifies a wxfilename; kNone if it is malformed (e.g. "cmd |").
OutputType ClassifyWxfilename(const std::string &wxfilename);
/// Splits "file:1234" into "file" and 1234; false if there is no offset.
bool SplitOffsetFilename(const std::string &rxfilename, std::string *file,
                         int64 *offset);
/// Human-readable form for messages ("standard input" for "-").
std::string PrintableRxfilename(const std::string &rxfilename);
std::string PrintableWxfilename(const std::string &wxfilename);

/// A std::streambuf over a file descriptor, with a position counter (so
/// tellg/tellp work on pipes too) and errno-preserving error reporting.
class FdStreambuf : public std::streambuf {
 public:
  /// Takes ownership of fd if `owns` (closed in Close()/destructor).
  FdStreambuf(int fd, bool owns, std::size_t buffer_size = 1 << 20);
  ~FdStreambuf() override;
  /// Flushes (if writing) and closes; false on any write or close error.
  bool Close();
  /// Byte position in the underlying file (start offset + bytes consumed or
  /// produced).
  int64 Position() const;
  /// Sets the logical starting offset (after an lseek done by the opener).
  void SetStartOffset(int64 offset) { base_offset_ = offset; }
  /// The errno of the first failed write, or 0.
  int write_errno() const { return write_errno_; }
  /// Reads or writes the descriptor through zlib's gzip format; call before
  /// any I/O.  `mode` is "rb" or "wb".  False if zlib cannot open it.
  bool UseGzip(const char *mode);
  bool gzip() const { return gz_ != nullptr; }

 protected:
  int_type underflow() override;
  int_type overflow(int_type c) override;
  int sync() override;
  std::streamsize xsgetn(char *s, std::streamsize n) override;
  std::streamsize xsputn(const char *s, std::streamsize n) override;
  pos_type seekoff(off_type off, std::ios_base::seekdir dir,
                   std::ios_base::openmode which) override;
  pos_type seekpos(pos_type pos, std::ios_base::openmode which) override;

 private:
  bool FlushOut();
  bool WriteAll(const char *s, std::size_t n);
  long RawRead(char *s, std::size_t n);
  int fd_;
  gzFile_s *gz_ = nullptr;
  bool owns_;
  std::unique_ptr<char[]> buf_;
  std::size_t size_;
  int64 base_offset_ = 0;  // file offset of the start of the stream
  int64 consumed_ = 0;     // bytes handed over for reading, before gptr window
  int64 produced_ = 0;     // bytes flushed to fd when writing
  int write_errno_ = 0;
  bool reading_ = false, writing_ = false;
  static constexpr std::size_t kPutback = 64;
};

/// An input opened from an rxfilename.  Detects the "\0B" binary header
/// when asked.
class Input {
 public:
  Input() {}
  /// Opens or throws an Error naming the file; if `binary` is non-null,
  /// consumes the Kaldi header and reports whether it was binary.
  Input(const std::string &rxfilename, bool *binary = nullptr);
  ~Input();
  Input(const Input &) = delete;
  Input &operator=(const Input &) = delete;

  /// Opens; false (with a warning logged) on failure.
  bool Open(const std::string &rxfilename, bool *binary = nullptr);
  bool IsOpen() const { return is_ != nullptr; }
  std::istream &Stream();
  /// Closes; returns the exit status of a pipe command (0 for files).
  int32 Close();
  /// Seeks an open regular file to a byte offset (false if not seekable).
  bool Seek(int64 offset);
  const std::string &filename() const { return filename_; }
  InputType type() const { return type_; }
  /// Current byte position (for error messages).
  int64 Position() const;

 private:
  std::string filename_;
  InputType type_ = InputType::kNone;
  FILE *pipe_ = nullptr;
  std::unique_ptr<FdStreambuf> buf_;
  std::unique_ptr<std::istream> is_;
};

/// An output opened from a wxfilename.  Files are written as given (use
/// WriteFileAtomic-style rename in callers that need atomic models).
class Output {
 public:
  Output() {}
  /// Opens or throws; writes the "\0B" header if binary && write_header.
  Output(const std::string &wxfilename, bool binary, bool write_header = true);
  /// Closes; a failure in the destructor is logged, not thrown.
  ~Output();
  Output(const Output &) = delete;
  Output &operator=(const Output &) = delete;

  bool Open(const std::string &wxfilename, bool binary, bool write_header);
  bool IsOpen() const { return os_ != nullptr; }
  std::ostream &Stream();
  /// Flushes and closes; false on a write error, a close error, or a pipe
  /// command that exited non-zero (each logged as a warning).
  bool Close();
  const std::string &filename() const { return filename_; }
  /// Bytes written so far (valid for files, pipes and stdout).
  int64 Position() const;

 private:
  std::string filename_;
  OutputType type_ = OutputType::kNone;
  FILE *pipe_ = nullptr;
  std::unique_ptr<FdStreambuf> buf_;
  std::unique_ptr<std::ostream> os_;
};

/// Reads a whole (small) file or pipe into a string; throws on failure.
std::string ReadWholeFile(const std::string &rxfilename);

/// Writes `contents` to `filename` via a temporary file and rename(), so
/// that a crash never leaves a half-written file.  Throws on failure.
void WriteFileAtomic(const std::string &filename, const std::string &contents);

/// Writes a Kaldi object: calls write(stream) on a Kaldi output stream
/// (binary header if binary).  A plain file gets the bytes through
/// WriteFileAtomic (a crash never leaves a half-written model; devices such
/// as /dev/null are written in place); a pipe or stdout is written directly.
/// Throws on failure, naming the wxfilename.
void WriteKaldiObjectAtomic(const std::string &wxfilename, bool binary,
                            const std::function<void(std::ostream &)> &write);

}  // namespace lipkit

#endif  // LIPKIT_UTIL_KALDI_IO_H_

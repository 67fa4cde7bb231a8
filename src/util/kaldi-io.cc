// util/kaldi-io.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "util/kaldi-io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <sstream>

#include <zlib.h>

#include "base/log.h"
#include "util/io-funcs.h"

namespace lipkit {

// ---------------------------------------------------------------- classify

namespace {

bool EndsWithPipe(const std::string &s) {
  size_t last = s.find_last_not_of(" \t");
  return last != std::string::npos && s[last] == '|';
}

bool StartsWithPipe(const std::string &s) {
  size_t first = s.find_first_not_of(" \t");
  return first != std::string::npos && s[first] == '|';
}

// "file:1234" -> true with the parts; "file" or "a:b" -> false.
bool SplitOffset(const std::string &s, std::string *file, int64 *offset) {
  size_t colon = s.rfind(':');
  if (colon == std::string::npos || colon + 1 == s.size() || colon == 0)
    return false;
  for (size_t i = colon + 1; i < s.size(); i++)
    if (!std::isdigit(static_cast<unsigned char>(s[i]))) return false;
  *file = s.substr(0, colon);
  *offset = std::stoll(s.substr(colon + 1));
  return true;
}

bool IsGzipName(const std::string &f) {
  std::string file = f;
  size_t colon = f.rfind(':');
  if (colon != std::string::npos &&
      f.find_first_not_of("0123456789", colon + 1) == std::string::npos)
    file = f.substr(0, colon);
  return file.size() > 3 && file.compare(file.size() - 3, 3, ".gz") == 0;
}

// popen() with a warning on failure; stdout is flushed first so that a
// command writing to it cannot interleave with our buffered output.
FILE *StartPipe(const std::string &cmd, const char *mode) {
  std::fflush(stdout);
  FILE *p = ::popen(cmd.c_str(), mode);
  if (p == nullptr)
    LK_WARN << "Failed to start command '" << cmd << "': " << std::strerror(errno);
  return p;
}

void IgnoreSigpipe() {
  static bool done = false;
  if (!done) {
    // A closed downstream pipe must show up as a write error (exit 1), not
    // kill the program silently with SIGPIPE.
    std::signal(SIGPIPE, SIG_IGN);
    done = true;
  }
}

}  // namespace

InputType ClassifyRxfilename(const std::string &f) {
  if (f.empty() || f == "-") return InputType::kStandard;
  if (StartsWithPipe(f)) return InputType::kNone;
  if (EndsWithPipe(f)) return InputType::kPipe;
  if (std::isspace(static_cast<unsigned char>(f.front())) ||
      std::isspace(static_cast<unsigned char>(f.back())))
    return InputType::kNone;
  std::string file;
  int64 offset;
  if (SplitOffset(f, &file, &offset)) return InputType::kOffsetFile;
  return InputType::kFile;
}

OutputType ClassifyWxfilename(const std::string &f) {
  if (f.empty() || f == "-") return OutputType::kStandard;
  if (StartsWithPipe(f)) return OutputType::kPipe;
  if (EndsWithPipe(f)) return OutputType::kNone;
  if (std::isspace(static_cast<unsigned char>(f.front())) ||
      std::isspace(static_cast<unsigned char>(f.back())))
    return OutputType::kNone;
  std::string file;
  int64 offset;
  if (SplitOffset(f, &file, &offset)) return OutputType::kNone;
  return OutputType::kFile;
}

bool SplitOffsetFilename(const std::string &rxfilename, std::string *file,
                         int64 *offset) {
  if (ClassifyRxfilename(rxfilename) != InputType::kOffsetFile) return false;
  return SplitOffset(rxfilename, file, offset);
}

std::string PrintableRxfilename(const std::string &f) {
  if (f.empty() || f == "-") return "standard input";
  return f;
}

std::string PrintableWxfilename(const std::string &f) {
  if (f.empty() || f == "-") return "standard output";
  return f;
}

// ------------------------------------------------------------ FdStreambuf

FdStreambuf::FdStreambuf(int fd, bool owns, std::size_t buffer_size)
    : fd_(fd), owns_(owns), size_(buffer_size) {
  if (size_ < 4 * kPutback) size_ = 4 * kPutback;
  setg(nullptr, nullptr, nullptr);
  setp(nullptr, nullptr);
}

FdStreambuf::~FdStreambuf() { Close(); }

bool FdStreambuf::UseGzip(const char *mode) {
  if (fd_ < 0) return false;
  // gzclose() closes the descriptor it was given; give zlib its own copy so
  // that ownership of fd_ stays as it was.
  int dup_fd = ::dup(fd_);
  if (dup_fd < 0) return false;
  gz_ = gzdopen(dup_fd, mode);
  if (gz_ == nullptr) {
    ::close(dup_fd);
    return false;
  }
  gzbuffer(gz_, 1 << 17);
  return true;
}

long FdStreambuf::RawRead(char *s, std::size_t n) {
  if (gz_ != nullptr) {
    int r = gzread(gz_, s, static_cast<unsigned>(std::min<std::size_t>(n, 1 << 30)));
    return r;
  }
  ssize_t r;
  do {
    r = ::read(fd_, s, n);
  } while (r < 0 && errno == EINTR);
  return r;
}

bool FdStreambuf::Close() {
  bool ok = true;
  if (writing_) ok = FlushOut();
  if (gz_ != nullptr) {
    int z = gzclose(gz_);
    gz_ = nullptr;
    if (z != Z_OK) {
      if (writing_ && write_errno_ == 0) write_errno_ = EIO;
      ok = false;
    }
  }
  if (fd_ >= 0 && owns_) {
    if (::close(fd_) != 0 && writing_) {
      if (write_errno_ == 0) write_errno_ = errno;
      ok = false;
    }
  }
  fd_ = -1;
  return ok && write_errno_ == 0;
}

int64 FdStreambuf::Position() const {
  if (writing_) return base_offset_ + produced_ + (pptr() - pbase());
  return base_offset_ + consumed_ - (egptr() - gptr());
}

FdStreambuf::int_type FdStreambuf::underflow() {
  if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
  if (fd_ < 0) return traits_type::eof();
  if (!buf_) buf_.reset(new char[size_]);
  reading_ = true;
  // Keep up to kPutback bytes before the new data for putback.
  std::size_t keep = 0;
  if (eback() != nullptr) {
    keep = std::min<std::size_t>(kPutback, gptr() - eback());
    std::memmove(buf_.get() + kPutback - keep, gptr() - keep, keep);
  }
  char *start = buf_.get() + kPutback;
  long n = RawRead(start, size_ - kPutback);
  if (n <= 0) {
    setg(start - keep, start, start);
    return traits_type::eof();
  }
  consumed_ += n;
  setg(start - keep, start, start + n);
  return traits_type::to_int_type(*gptr());
}

std::streamsize FdStreambuf::xsgetn(char *s, std::streamsize n) {
  std::streamsize done = 0;
  std::streamsize avail = egptr() - gptr();
  if (avail > 0) {
    std::streamsize take = std::min(avail, n);
    std::memcpy(s, gptr(), take);
    gbump(static_cast<int>(take));
    done += take;
  }
  if (done == n) return done;
  if (n - done < static_cast<std::streamsize>(size_ / 2)) {
    // Small remainder: go through the buffer.
    while (done < n) {
      if (underflow() == traits_type::eof()) break;
      std::streamsize a = egptr() - gptr();
      std::streamsize take = std::min(a, n - done);
      std::memcpy(s + done, gptr(), take);
      gbump(static_cast<int>(take));
      done += take;
    }
    return done;
  }
  // Large read: straight from the descriptor into the caller's memory.
  reading_ = true;
  while (done < n && fd_ >= 0) {
    long r = RawRead(s + done, n - done);
    if (r <= 0) break;
    consumed_ += r;
    done += r;
  }
  // The putback area no longer matches the stream; drop it.
  if (buf_) setg(buf_.get() + kPutback, buf_.get() + kPutback,
                 buf_.get() + kPutback);
  return done;
}

bool FdStreambuf::WriteAll(const char *s, std::size_t n) {
  if (write_errno_ != 0) return false;
  if (fd_ < 0) {
    write_errno_ = EBADF;
    return false;
  }
  while (n > 0) {
    long w;
    if (gz_ != nullptr) {
      unsigned chunk = static_cast<unsigned>(std::min<std::size_t>(n, 1 << 30));
      w = gzwrite(gz_, s, chunk);
      if (w <= 0) {
        write_errno_ = errno ? errno : EIO;
        return false;
      }
    } else {
      w = ::write(fd_, s, n);
    }
    if (w < 0) {
      if (errno == EINTR) continue;
      write_errno_ = errno;
      return false;
    }
    s += w;
    n -= w;
    produced_ += w;
  }
  return true;
}

bool FdStreambuf::FlushOut() {
  if (!writing_) return true;
  std::size_t n = pptr() - pbase();
  bool ok = WriteAll(pbase(), n);
  setp(buf_.get(), buf_.get() + size_);
  return ok;
}

FdStreambuf::int_type FdStreambuf::overflow(int_type c) {
  if (!writing_) {
    if (!buf_) buf_.reset(new char[size_]);
    writing_ = true;
    setp(buf_.get(), buf_.get() + size_);
  } else if (!FlushOut()) {
    return traits_type::eof();
  }
  if (!traits_type::eq_int_type(c, traits_type::eof())) {
    *pptr() = traits_type::to_char_type(c);
    pbump(1);
  }
  return traits_type::not_eof(c);
}

std::streamsize FdStreambuf::xsputn(const char *s, std::streamsize n) {
  if (!writing_) {
    if (overflow(traits_type::eof()) == traits_type::eof()) return 0;
  }
  std::streamsize room = epptr() - pptr();
  if (n <= room) {
    std::memcpy(pptr(), s, n);
    pbump(static_cast<int>(n));
    return n;
  }
  if (n < static_cast<std::streamsize>(size_ / 2)) {
    std::memcpy(pptr(), s, room);
    pbump(static_cast<int>(room));
    if (!FlushOut()) return room;
    std::memcpy(pptr(), s + room, n - room);
    pbump(static_cast<int>(n - room));
    return n;
  }
  if (!FlushOut()) return 0;
  if (!WriteAll(s, n)) return 0;
  return n;
}

int FdStreambuf::sync() {
  if (writing_) return FlushOut() ? 0 : -1;
  return 0;
}

FdStreambuf::pos_type FdStreambuf::seekoff(off_type off,
                                           std::ios_base::seekdir dir,
                                           std::ios_base::openmode which) {
  if (dir == std::ios_base::cur && off == 0) return pos_type(Position());
  if (dir == std::ios_base::beg) return seekpos(pos_type(off), which);
  return pos_type(off_type(-1));
}

FdStreambuf::pos_type FdStreambuf::seekpos(pos_type pos,
                                           std::ios_base::openmode which) {
  if (writing_ || !(which & std::ios_base::in) || fd_ < 0 || gz_ != nullptr)
    return pos_type(off_type(-1));
  int64 target = static_cast<int64>(pos);
  // Inside the current buffer: just move the pointer.
  int64 window_start = base_offset_ + consumed_ - (egptr() - eback());
  int64 window_end = base_offset_ + consumed_;
  if (eback() != nullptr && target >= window_start && target <= window_end) {
    setg(eback(), eback() + (target - window_start), egptr());
    return pos;
  }
  if (::lseek(fd_, target, SEEK_SET) < 0) return pos_type(off_type(-1));
  base_offset_ = target;
  consumed_ = 0;
  if (buf_)
    setg(buf_.get() + kPutback, buf_.get() + kPutback, buf_.get() + kPutback);
  else
    setg(nullptr, nullptr, nullptr);
  return pos;
}

// ------------------------------------------------------------------ Input

Input::Input(const std::string &rxfilename, bool *binary) {
  if (!Open(rxfilename, binary))
    LK_ERR << "Failed to open input " << PrintableRxfilename(rxfilename);
}

Input::~Input() {
  if (IsOpen()) Close();
}

bool Input::Open(const std::string &rxfilename, bool *binary) {
  if (IsOpen()) Close();
  filename_ = rxfilename;
  type_ = ClassifyRxfilename(rxfilename);
  int fd = -1;
  bool owns = true;
  int64 offset = 0;
  switch (type_) {
    case InputType::kNone:
      LK_WARN << "Invalid input filename '" << rxfilename << "'";
      return false;
    case InputType::kStandard:
      fd = 0;
      owns = false;
      break;
    case InputType::kFile:
    case InputType::kOffsetFile: {
      std::string file = rxfilename;
      if (type_ == InputType::kOffsetFile) SplitOffset(rxfilename, &file, &offset);
      fd = ::open(file.c_str(), O_RDONLY);
      if (fd < 0) {
        LK_WARN << "Cannot open " << file << " for reading: "
                << std::strerror(errno);
        return false;
      }
      struct stat st;
      if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
        ::close(fd);
        LK_WARN << "Cannot read " << file << ": it is a directory";
        return false;
      }
      if (offset > 0 && ::lseek(fd, offset, SEEK_SET) != offset) {
        LK_WARN << "Cannot seek to byte " << offset << " in " << file;
        ::close(fd);
        return false;
      }
      break;
    }
    case InputType::kPipe: {
      pipe_ = StartPipe(rxfilename.substr(0, rxfilename.find_last_of('|')), "r");
      if (pipe_ == nullptr) return false;
      fd = ::fileno(pipe_);
      owns = false;
      break;
    }
  }
  buf_.reset(new FdStreambuf(fd, owns));
  buf_->SetStartOffset(offset);
  if (IsGzipName(rxfilename) && type_ == InputType::kFile) {
    if (!buf_->UseGzip("rb")) {
      LK_WARN << "zlib cannot read " << rxfilename;
      buf_.reset();
      return false;
    }
  } else if (IsGzipName(rxfilename) && type_ == InputType::kOffsetFile) {
    LK_WARN << "Cannot seek to a byte offset in a gzip file: " << rxfilename;
    buf_.reset();
    return false;
  }
  is_.reset(new std::istream(buf_.get()));
  if (binary != nullptr) {
    try {
      InitKaldiInputStream(*is_, binary);
    } catch (const Error &e) {
      LK_WARN << "Reading " << PrintableRxfilename(rxfilename) << ": "
              << e.message();
      Close();
      return false;
    }
  }
  return true;
}

std::istream &Input::Stream() {
  if (!is_) LK_ERR << "Input::Stream(): input is not open";
  return *is_;
}

int64 Input::Position() const { return buf_ ? buf_->Position() : 0; }

bool Input::Seek(int64 offset) {
  if (!is_ || (type_ != InputType::kFile && type_ != InputType::kOffsetFile))
    return false;
  is_->clear();
  return buf_->pubseekpos(offset, std::ios_base::in) ==
         std::streampos(offset);
}

int32 Input::Close() {
  int32 status = 0;
  is_.reset();
  if (buf_) buf_->Close();
  buf_.reset();
  if (pipe_ != nullptr) {
    int s = ::pclose(pipe_);
    pipe_ = nullptr;
    if (s == -1)
      status = -1;
    else if (WIFEXITED(s))
      status = WEXITSTATUS(s);
    else
      status = 128 + (WIFSIGNALED(s) ? WTERMSIG(s) : 0);
  }
  type_ = InputType::kNone;
  return status;
}

// ----------------------------------------------------------------- Output

Output::Output(const std::string &wxfilename, bool binary, bool write_header) {
  if (!Open(wxfilename, binary, write_header))
    LK_ERR << "Failed to open output " << PrintableWxfilename(wxfilename);
}

Output::~Output() {
  if (IsOpen() && !Close())
    LK_WARN << "Error closing output " << PrintableWxfilename(filename_);
}

bool Output::Open(const std::string &wxfilename, bool binary,
                  bool write_header) {
  if (IsOpen() && !Close())
    LK_WARN << "Error closing output " << PrintableWxfilename(filename_);
  IgnoreSigpipe();
  filename_ = wxfilename;
  type_ = ClassifyWxfilename(wxfilename);
  int fd = -1;
  bool owns = true;
  switch (type_) {
    case OutputType::kNone:
      LK_WARN << "Invalid output filename '" << wxfilename << "'";
      return false;
    case OutputType::kStandard:
      std::fflush(stdout);
      fd = 1;
      owns = false;
      break;
    case OutputType::kFile:
      fd = ::open(wxfilename.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0666);
      if (fd < 0) {
        LK_WARN << "Cannot open " << wxfilename << " for writing: "
                << std::strerror(errno);
        return false;
      }
      break;
    case OutputType::kPipe: {
      pipe_ = StartPipe(wxfilename.substr(wxfilename.find_first_of('|') + 1), "w");
      if (pipe_ == nullptr) return false;
      fd = ::fileno(pipe_);
      owns = false;
      break;
    }
  }
  buf_.reset(new FdStreambuf(fd, owns));
  if (type_ == OutputType::kFile && IsGzipName(wxfilename) &&
      !buf_->UseGzip("wb6")) {
    LK_WARN << "zlib cannot write " << wxfilename;
    buf_.reset();
    return false;
  }
  os_.reset(new std::ostream(buf_.get()));
  InitKaldiOutputStream(*os_, binary && write_header);
  return true;
}

std::ostream &Output::Stream() {
  if (!os_) LK_ERR << "Output::Stream(): output is not open";
  return *os_;
}

int64 Output::Position() const { return buf_ ? buf_->Position() : 0; }

bool Output::Close() {
  if (!os_) return true;
  bool ok = true;
  os_->flush();
  if (os_->fail()) ok = false;
  os_.reset();
  if (!buf_->Close()) ok = false;
  int err = buf_->write_errno();
  buf_.reset();
  if (!ok)
    LK_WARN << "Write error on " << PrintableWxfilename(filename_) << ": "
            << (err ? std::strerror(err) : "stream failure");
  if (pipe_ != nullptr) {
    int s = ::pclose(pipe_);
    pipe_ = nullptr;
    if (s == -1 || !WIFEXITED(s) || WEXITSTATUS(s) != 0) {
      LK_WARN << "Output pipe '" << filename_ << "' "
              << (s == -1             ? std::string("could not be closed")
                  : WIFEXITED(s)      ? "exited with status " +
                                       std::to_string(WEXITSTATUS(s))
                                      : "was killed by a signal");
      ok = false;
    }
  }
  type_ = OutputType::kNone;
  return ok;
}

// ------------------------------------------------------------- whole files

std::string ReadWholeFile(const std::string &rxfilename) {
  Input in(rxfilename);
  std::ostringstream ss;
  ss << in.Stream().rdbuf();
  int32 status = in.Close();
  if (status != 0)
    LK_ERR << "Command " << rxfilename << " exited with status " << status;
  return ss.str();
}

void WriteFileAtomic(const std::string &filename,
                     const std::string &contents) {
  struct stat st;
  if (::stat(filename.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    // A device or a fifo (/dev/null, /dev/stdout): renaming over it would
    // replace the device with a regular file, so write straight into it.
    Output out(filename, false, false);
    out.Stream().write(contents.data(), contents.size());
    if (!out.Close()) LK_ERR << "Failed to write " << filename;
    return;
  }
  // Keep a ".gz" suffix last so that the temporary file is compressed too.
  std::string tmp = filename + ".tmp." + std::to_string(::getpid()) +
                    (IsGzipName(filename) ? ".gz" : "");
  {
    Output out(tmp, false, false);
    out.Stream().write(contents.data(), contents.size());
    if (!out.Close()) {
      ::unlink(tmp.c_str());
      LK_ERR << "Failed to write " << tmp;
    }
  }
  if (std::rename(tmp.c_str(), filename.c_str()) != 0) {
    int e = errno;
    ::unlink(tmp.c_str());
    LK_ERR << "Failed to rename " << tmp << " to " << filename << ": "
           << std::strerror(e);
  }
}

void WriteKaldiObjectAtomic(const std::string &wxfilename, bool binary,
                            const std::function<void(std::ostream &)> &write) {
  if (ClassifyWxfilename(wxfilename) == OutputType::kFile) {
    std::ostringstream os;
    InitKaldiOutputStream(os, binary);
    write(os);
    WriteFileAtomic(wxfilename, os.str());
    return;
  }
  Output out(wxfilename, binary);
  write(out.Stream());
  if (!out.Close()) LK_ERR << "Failed to write " << PrintableWxfilename(wxfilename);
}

}  // namespace lipkit

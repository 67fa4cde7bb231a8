// base/log.h -- Kaldi-style logging and errors for lipkit.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_BASE_LOG_H_
#define LIPKIT_BASE_LOG_H_

#include <sstream>
#include <stdexcept>
#include <string>

namespace lipkit {

/// Version string printed in every log line, as in "compute-lmfb[0.1]".
extern const char *kVersion;

/// The exception thrown by LK_ERR.  what() holds the whole formatted line,
/// "ERROR (prog[ver]:Func():file.cc:12) message", ready to print.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string &what) : std::runtime_error(what), message_(what) {}
  Error(const std::string &what, const std::string &message)
      : std::runtime_error(what), message_(message) {}
  /// The message alone, without the "ERROR (prog...)" prefix, for errors
  /// that are caught and re-raised with more context.
  const std::string &message() const { return message_; }

 private:
  std::string message_;
};

/// Program name shown in log lines; set from argv[0] by ParseOptions.
void SetProgramName(const char *argv0);
const char *GetProgramName();

/// Verbose level: LK_VLOG(n) prints when n <= level (set by --verbose).
void SetVerboseLevel(int level);
int GetVerboseLevel();

namespace internal {

enum { kLogError = -2, kLogWarning = -1, kLogInfo = 0 };

/// Collects one message; the macros hand it to a LogWriter or ErrorThrower.
class LogMessage {
 public:
  LogMessage(int level, const char *func, const char *file, int line)
      : level_(level), func_(func), file_(file), line_(line) {}
  template <typename T>
  LogMessage &operator<<(const T &value) {
    ss_ << value;
    return *this;
  }
  /// Formats "LOG (prog[ver]:Func():file:line) msg".
  std::string Format() const;
  /// The message text alone.
  std::string Text() const { return ss_.str(); }
  int level() const { return level_; }

 private:
  int level_;
  const char *func_;
  const char *file_;
  int line_;
  std::ostringstream ss_;
};

/// `LogWriter() = msg` prints msg to stderr (operator= binds after <<).
struct LogWriter {
  void operator=(const LogMessage &msg);
};

/// `ErrorThrower() = msg` throws lipkit::Error.
struct ErrorThrower {
  [[noreturn]] void operator=(const LogMessage &msg);
};

}  // namespace internal
}  // namespace lipkit

#define LK_LOG_MSG_(level) \
  ::lipkit::internal::LogMessage(level, __func__, __FILE__, __LINE__)

/// Informational line on stderr.
#define LK_LOG \
  ::lipkit::internal::LogWriter() = LK_LOG_MSG_(::lipkit::internal::kLogInfo)
/// Warning on stderr; execution continues.
#define LK_WARN                      \
  ::lipkit::internal::LogWriter() = \
      LK_LOG_MSG_(::lipkit::internal::kLogWarning)
/// Throws lipkit::Error with the formatted message.
#define LK_ERR                          \
  ::lipkit::internal::ErrorThrower() = \
      LK_LOG_MSG_(::lipkit::internal::kLogError)
/// Verbose log, printed when --verbose >= n.
#define LK_VLOG(n)                              \
  if ((n) > ::lipkit::GetVerboseLevel()) {      \
  } else                                        \
    ::lipkit::internal::LogWriter() = LK_LOG_MSG_(n)

/// Programmer invariant (never for checking user input).  Always compiled in.
#define LK_ASSERT(cond)                                         \
  do {                                                          \
    if (!(cond)) LK_ERR << "Assertion failed: (" << #cond << ")"; \
  } while (0)

#endif  // LIPKIT_BASE_LOG_H_

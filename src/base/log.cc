// base/log.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "base/log.h"

#include <cstdio>
#include <cstring>
#include <string>

namespace lipkit {

const char *kVersion = "0.1";

namespace {
std::string g_program_name;
int g_verbose_level = 0;
}  // namespace

void SetProgramName(const char *argv0) {
  if (argv0 == nullptr) return;
  const char *slash = std::strrchr(argv0, '/');
  g_program_name = slash ? slash + 1 : argv0;
}

const char *GetProgramName() { return g_program_name.c_str(); }

void SetVerboseLevel(int level) { g_verbose_level = level; }
int GetVerboseLevel() { return g_verbose_level; }

namespace internal {

std::string LogMessage::Format() const {
  std::string prefix;
  if (level_ == kLogError)
    prefix = "ERROR";
  else if (level_ == kLogWarning)
    prefix = "WARNING";
  else if (level_ == kLogInfo)
    prefix = "LOG";
  else
    prefix = "VLOG[" + std::to_string(level_) + "]";
  const char *base = std::strrchr(file_, '/');
  base = base ? base + 1 : file_;
  std::string out = prefix + " (";
  out += g_program_name.empty() ? "lipkit" : g_program_name;
  out += "[";
  out += kVersion;
  out += "]:";
  out += func_;
  out += "():";
  out += base;
  out += ":" + std::to_string(line_) + ") ";
  out += ss_.str();
  return out;
}

void LogWriter::operator=(const LogMessage &msg) {
  std::string line = msg.Format();
  line += '\n';
  std::fwrite(line.data(), 1, line.size(), stderr);
  std::fflush(stderr);
}

void ErrorThrower::operator=(const LogMessage &msg) {
  throw Error(msg.Format(), msg.Text());
}

}  // namespace internal
}  // namespace lipkit

// util/parse-options.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "util/parse-options.h"

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

#include "base/log.h"
#include "util/text-utils.h"

namespace lipkit {

ParseOptions::ParseOptions(const char *usage) : usage_(usage) {
  RegisterCommon("config", kString, &config_,
                 "Configuration file to read (one --name=value per line, "
                 "'#' comments); command-line options override it");
  RegisterCommon("verbose", kInt32, &verbose_,
                 "Verbose level (higher prints more VLOG lines)");
  RegisterCommon("print-args", kBool, &print_args_,
                 "Print the command line to stderr");
  RegisterCommon("help", kBool, &help_, "Print this usage message and exit");
}

std::string ParseOptions::Normalize(const std::string &name) {
  std::string out = name;
  for (char &c : out)
    if (c == '_') c = '-';
  return out;
}

void ParseOptions::RegisterCommon(const std::string &name, Type type,
                                  void *ptr, const std::string &doc) {
  std::string key = Normalize(name);
  LK_ASSERT(ptr != nullptr);
  if (options_.count(key)) LK_ERR << "Option --" << key << " registered twice";
  Option opt{type, ptr, doc, ""};
  opt.default_value = ValueString(opt);
  options_[key] = opt;
}

void ParseOptions::Register(const std::string &n, bool *p,
                            const std::string &d) {
  RegisterCommon(n, kBool, p, d);
}
void ParseOptions::Register(const std::string &n, int32 *p,
                            const std::string &d) {
  RegisterCommon(n, kInt32, p, d);
}
void ParseOptions::Register(const std::string &n, uint32 *p,
                            const std::string &d) {
  RegisterCommon(n, kUint32, p, d);
}
void ParseOptions::Register(const std::string &n, float *p,
                            const std::string &d) {
  RegisterCommon(n, kFloat, p, d);
}
void ParseOptions::Register(const std::string &n, double *p,
                            const std::string &d) {
  RegisterCommon(n, kDouble, p, d);
}
void ParseOptions::Register(const std::string &n, std::string *p,
                            const std::string &d) {
  RegisterCommon(n, kString, p, d);
}

std::string ParseOptions::ValueString(const Option &opt) const {
  std::ostringstream os;
  switch (opt.type) {
    case kBool:
      os << (*static_cast<bool *>(opt.ptr) ? "true" : "false");
      break;
    case kInt32:
      os << *static_cast<int32 *>(opt.ptr);
      break;
    case kUint32:
      os << *static_cast<uint32 *>(opt.ptr);
      break;
    case kFloat:
      os << *static_cast<float *>(opt.ptr);
      break;
    case kDouble:
      os << *static_cast<double *>(opt.ptr);
      break;
    case kString:
      os << *static_cast<std::string *>(opt.ptr);
      break;
  }
  return os.str();
}

void ParseOptions::SetOption(const std::string &raw_key,
                             const std::string &value, bool has_equals,
                             const std::string &where) {
  std::string key = Normalize(raw_key);
  auto it = options_.find(key);
  if (it == options_.end())
    LK_ERR << "Unknown option --" << key << where
           << " (run with --help to list the options)";
  Option &opt = it->second;
  if (!has_equals && opt.type != kBool)
    LK_ERR << "Option --" << key << where << " needs a value: --" << key
           << "=<value>";
  const char *what = nullptr;
  switch (opt.type) {
    case kBool: {
      if (!has_equals || value == "true" || value == "1") {
        *static_cast<bool *>(opt.ptr) = true;
      } else if (value == "false" || value == "0") {
        *static_cast<bool *>(opt.ptr) = false;
      } else {
        what = "true or false";
      }
      break;
    }
    case kInt32: {
      int32 v;
      if (ConvertStringToInteger(value, &v))
        *static_cast<int32 *>(opt.ptr) = v;
      else
        what = "a 32-bit integer";
      break;
    }
    case kUint32: {
      uint32 v;
      if (ConvertStringToInteger(value, &v))
        *static_cast<uint32 *>(opt.ptr) = v;
      else
        what = "a non-negative 32-bit integer";
      break;
    }
    case kFloat: {
      float v;
      if (ConvertStringToReal(value, &v))
        *static_cast<float *>(opt.ptr) = v;
      else
        what = "a number";
      break;
    }
    case kDouble: {
      double v;
      if (ConvertStringToReal(value, &v))
        *static_cast<double *>(opt.ptr) = v;
      else
        what = "a number";
      break;
    }
    case kString:
      *static_cast<std::string *>(opt.ptr) = value;
      break;
  }
  if (what != nullptr)
    LK_ERR << "Invalid value '" << value << "' for option --" << key << where
           << ": expected " << what;
  if (key == "verbose") SetVerboseLevel(verbose_);
}

void ParseOptions::ReadConfigFile(const std::string &filename) {
  std::ifstream is(filename);
  if (!is) LK_ERR << "Cannot open config file " << filename;
  std::string line;
  int lineno = 0;
  while (std::getline(is, line)) {
    ++lineno;
    size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    Trim(&line);
    if (line.empty()) continue;
    std::string where =
        " (in config file " + filename + ", line " + std::to_string(lineno) + ")";
    if (line.compare(0, 2, "--") != 0)
      LK_ERR << "Bad line '" << line << "'" << where
             << ": expected --name=value";
    size_t eq = line.find('=');
    std::string key = line.substr(2, eq == std::string::npos ? std::string::npos
                                                             : eq - 2);
    std::string value = eq == std::string::npos ? "" : line.substr(eq + 1);
    Trim(&key);
    Trim(&value);
    if (key == "config") LK_ERR << "Nested --config" << where << " not allowed";
    SetOption(key, value, eq != std::string::npos, where);
  }
  if (is.bad()) LK_ERR << "Error reading config file " << filename;
}

int ParseOptions::Read(int argc, const char *const *argv) {
  SetProgramName(argv[0]);
  command_line_.clear();
  for (int i = 0; i < argc; i++) {
    if (i) command_line_ += ' ';
    command_line_ += argv[i];
  }
  // --config first, so that the command line overrides it.
  for (int i = 1; i < argc; i++) {
    std::string arg = argv[i];
    if (arg == "--") break;
    if (arg.compare(0, 9, "--config=") == 0) ReadConfigFile(arg.substr(9));
  }
  positional_.clear();
  bool options_done = false;
  for (int i = 1; i < argc; i++) {
    std::string arg = argv[i];
    if (!options_done && arg == "--") {
      options_done = true;
      continue;
    }
    if (!options_done && arg.size() > 2 && arg.compare(0, 2, "--") == 0) {
      size_t eq = arg.find('=');
      std::string key = arg.substr(2, eq == std::string::npos
                                          ? std::string::npos
                                          : eq - 2);
      std::string value = eq == std::string::npos ? "" : arg.substr(eq + 1);
      if (Normalize(key) == "config") continue;
      SetOption(key, value, eq != std::string::npos, "");
    } else {
      positional_.push_back(arg);
    }
  }
  if (help_) {
    std::string text = usage_;
    std::printf("%s\n", text.c_str());
    std::printf("Options:\n");
    for (const auto &kv : options_)
      std::printf("  --%-28s : %s (%s, default = %s)\n", kv.first.c_str(),
                  kv.second.doc.c_str(),
                  kv.second.type == kBool     ? "bool"
                  : kv.second.type == kInt32  ? "int"
                  : kv.second.type == kUint32 ? "uint"
                  : kv.second.type == kFloat  ? "float"
                  : kv.second.type == kDouble ? "double"
                                              : "string",
                  kv.second.default_value.c_str());
    std::fflush(stdout);
    std::exit(0);
  }
  if (print_args_)
    std::fprintf(stderr, "%s \n", command_line_.c_str());
  std::fflush(stderr);
  return NumArgs();
}

void ParseOptions::PrintUsage(bool print_command_line) const {
  std::fprintf(stderr, "%s\n", usage_.c_str());
  std::fprintf(stderr, "Options:\n");
  for (const auto &kv : options_)
    std::fprintf(stderr, "  --%-28s : %s (default = %s)\n", kv.first.c_str(),
                 kv.second.doc.c_str(), kv.second.default_value.c_str());
  if (print_command_line)
    std::fprintf(stderr, "Command line was: %s\n", command_line_.c_str());
}

std::string ParseOptions::GetArg(int i) const {
  if (i < 1 || i > NumArgs())
    LK_ERR << "Positional argument " << i << " is missing (got " << NumArgs()
           << ")";
  return positional_[i - 1];
}

std::string ParseOptions::GetOptArg(int i) const {
  if (i < 1 || i > NumArgs()) return "";
  return positional_[i - 1];
}

std::string ParseOptions::ToString() const {
  std::string out;
  for (const auto &kv : options_) {
    if (kv.first == "help" || kv.first == "config") continue;
    out += "--" + kv.first + "=" + ValueString(kv.second) + "\n";
  }
  return out;
}

}  // namespace lipkit

// util/parse-options.h -- command-line parsing in Kaldi's style.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_UTIL_PARSE_OPTIONS_H_
#define LIPKIT_UTIL_PARSE_OPTIONS_H_

#include <map>
#include <string>
#include <vector>

#include "base/types.h"
#include "util/options-itf.h"

namespace lipkit {

/// Parses `--name=value` options (from the command line and from
/// `--config=file`) and collects positional arguments.
///
/// Built-in options: --help, --config, --verbose, --print-args.
/// `--name` alone sets a bool to true.  Underscores in names are read as
/// dashes.  `--` ends the options.  An unknown option, a badly typed value
/// or a missing config file is an error (lipkit::Error).
class ParseOptions : public OptionsItf {
 public:
  explicit ParseOptions(const char *usage);

  void Register(const std::string &name, bool *ptr,
                const std::string &doc) override;
  void Register(const std::string &name, int32 *ptr,
                const std::string &doc) override;
  void Register(const std::string &name, uint32 *ptr,
                const std::string &doc) override;
  void Register(const std::string &name, float *ptr,
                const std::string &doc) override;
  void Register(const std::string &name, double *ptr,
                const std::string &doc) override;
  void Register(const std::string &name, std::string *ptr,
                const std::string &doc) override;

  /// Parses argv and sets the program name used in log lines.  On --help
  /// prints the usage (to stdout, so it can be paged) and exits with 0.
  /// Returns the number of positional arguments.
  int Read(int argc, const char *const *argv);

  /// Reads "--name=value" lines from a file ('#' starts a comment).
  void ReadConfigFile(const std::string &filename);

  /// Prints the usage text and every option with its default to stderr.
  void PrintUsage(bool print_command_line = false) const;

  /// Number of positional arguments.
  int NumArgs() const { return static_cast<int>(positional_.size()); }
  /// Positional argument i, 1-based as in Kaldi; an error if missing.
  std::string GetArg(int i) const;
  /// Positional argument i, or "" if absent.
  std::string GetOptArg(int i) const;

  /// The effective configuration as "--name=value" lines.
  std::string ToString() const;

 private:
  enum Type { kBool, kInt32, kUint32, kFloat, kDouble, kString };
  struct Option {
    Type type;
    void *ptr;
    std::string doc;
    std::string default_value;
  };
  void RegisterCommon(const std::string &name, Type type, void *ptr,
                      const std::string &doc);
  static std::string Normalize(const std::string &name);
  std::string ValueString(const Option &opt) const;
  void SetOption(const std::string &key, const std::string &value,
                 bool has_equals, const std::string &where);

  std::string usage_;
  std::map<std::string, Option> options_;
  std::vector<std::string> positional_;
  std::string config_;
  int32 verbose_ = 0;
  bool print_args_ = true;
  bool help_ = false;
  std::string command_line_;
};

}  // namespace lipkit

#endif  // LIPKIT_UTIL_PARSE_OPTIONS_H_

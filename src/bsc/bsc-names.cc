// bsc/bsc-names.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "bsc/bsc-names.h"


#include "base/log.h"
#include "util/kaldi-io.h"
#include "util/text-utils.h"

namespace lipkit {

std::string AsciiLower(const std::string &s) {
  std::string out = s;
  for (char &c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

namespace {
// Names go into CSV headers and JSON, so they must be plain tokens.
bool IsValidName(const std::string &name) {
  if (name.empty()) return false;
  for (char c : name) {
    unsigned char u = static_cast<unsigned char>(c);
    if (u <= ' ' || u == 127 || c == ',' || c == '"') return false;
  }
  return true;
}
}  // namespace

BscNames::BscNames(const std::vector<std::string> &names,
                   const std::string &source)
    : names_(names), source_(source) {
  for (size_t j = 0; j < names_.size(); ++j) {
    const std::string &n = names_[j];
    if (!IsValidName(n))
      LK_ERR << source << ": invalid blendshape name '" << n
             << "' (names are single tokens without ',' or '\"')";
    auto it = index_.find(n);
    if (it != index_.end())
      LK_ERR << source << ": duplicate blendshape name '" << n << "' (entries "
             << it->second + 1 << " and " << j + 1 << ")";
    std::string lower = AsciiLower(n);
    auto lt = index_lower_.find(lower);
    if (lt != index_lower_.end())
      LK_ERR << source << ": blendshape names '" << names_[lt->second]
             << "' and '" << n
             << "' differ only in case (Live Link Face files could not "
                "tell them apart)";
    index_[n] = static_cast<int32>(j);
    index_lower_[lower] = static_cast<int32>(j);
  }
}

BscNames BscNames::Parse(const std::string &text, const std::string &source) {
  std::vector<std::string> names;
  std::vector<int32> lines;
  for (const ContentLine &c : ContentLines(text)) {
    const int32 line_no = c.line_no;
    const std::vector<std::string> &fields = c.fields;
    if (fields.size() != 1)
      LK_ERR << source << ":" << line_no
             << ": expected one blendshape name, got '" << c.text << "'";
    for (size_t k = 0; k < names.size(); ++k)
      if (names[k] == fields[0])
        LK_ERR << source << ":" << line_no << ": duplicate blendshape name '"
               << fields[0] << "' (first on line " << lines[k] << ")";
    names.push_back(fields[0]);
    lines.push_back(line_no);
  }
  if (names.empty()) LK_ERR << source << ": no blendshape names in file";
  return BscNames(names, source);
}

BscNames BscNames::Read(const std::string &rxfilename) {
  return Parse(ReadWholeFile(rxfilename), PrintableRxfilename(rxfilename));
}

int32 BscNames::Index(const std::string &name) const {
  auto it = index_.find(name);
  return it == index_.end() ? -1 : it->second;
}

int32 BscNames::IndexIgnoreCase(const std::string &name) const {
  auto it = index_lower_.find(AsciiLower(name));
  return it == index_lower_.end() ? -1 : it->second;
}

int32 BscNames::IndexOrError(const std::string &name,
                             const std::string &what) const {
  int32 j = Index(name);
  if (j < 0) {
    std::string hint;
    int32 k = IndexIgnoreCase(name);
    if (k >= 0) hint = " (did you mean '" + names_[k] + "'?)";
    LK_ERR << what << ": unknown blendshape name '" << name << "'" << hint
           << "; it is not among the " << Dim() << " names of " << source_;
  }
  return j;
}

std::vector<int32> BscNames::Indices(const std::vector<std::string> &names,
                                     const std::string &what) const {
  std::vector<int32> out;
  std::map<std::string, bool> seen;
  for (const std::string &n : names) {
    if (seen.count(n))
      LK_ERR << what << ": blendshape name '" << n << "' given twice";
    seen[n] = true;
    out.push_back(IndexOrError(n, what));
  }
  return out;
}

std::vector<std::string> SplitNameList(const std::string &list) {
  std::vector<std::string> fields, out;
  SplitStringToVector(list, ",", false, &fields);
  for (std::string f : fields) {
    Trim(&f);
    if (f.empty()) {
      if (fields.size() == 1) continue;
      LK_ERR << "empty name in list '" << list << "'";
    }
    out.push_back(f);
  }
  return out;
}

std::vector<int32> ColumnMap(const BscNames &from, const BscNames &to) {
  std::vector<int32> map(to.Dim());
  for (int32 j = 0; j < to.Dim(); ++j) map[j] = from.Index(to.Name(j));
  return map;
}

void MapColumns(const MatrixF &in, const std::vector<int32> &map, float fill, MatrixF *out) {
  out->setConstant(in.rows(), static_cast<Eigen::Index>(map.size()), fill);
  for (size_t j = 0; j < map.size(); ++j)
    if (map[j] >= 0) out->col(j) = in.col(map[j]);
}

}  // namespace lipkit

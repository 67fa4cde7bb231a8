// bsc/bsc-weight-table.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "bsc/bsc-weight-table.h"

#include <cmath>
#include <map>
#include <set>

#include "base/log.h"
#include "util/kaldi-io.h"
#include "util/text-utils.h"

namespace lipkit {

WeightTable WeightTable::Parse(const std::string &text,
                               const std::string &source,
                               const std::string &entry_what,
                               const std::string &term_what) {
  WeightTable table;
  table.source = source;
  std::map<std::string, int32> first_line;
  for (const ContentLine &c : ContentLines(text)) {
    const int32 line_no = c.line_no;
    const std::vector<std::string> &fields = c.fields;
    WeightTableEntry e;
    e.name = fields[0];
    e.line = line_no;
    const std::string where = source + ":" + std::to_string(line_no);
    if (e.name.find('=') != std::string::npos)
      LK_ERR << where << ": expected a " << entry_what
             << " name first, got '" << e.name << "'";
    auto it = first_line.find(e.name);
    if (it != first_line.end())
      LK_ERR << where << ": " << entry_what << " '" << e.name
             << "' is already on line " << it->second;
    first_line[e.name] = line_no;
    std::map<std::string, bool> seen;
    for (size_t k = 1; k < fields.size(); ++k) {
      const std::string &f = fields[k];
      size_t eq = f.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == f.size())
        LK_ERR << where << ": expected <" << term_what << ">=<weight>, got '"
               << f << "'";
      std::string term = f.substr(0, eq), value = f.substr(eq + 1);
      double w = 0;
      if (!ConvertStringToReal(value, &w) || !std::isfinite(w))
        LK_ERR << where << ": weight of " << term_what << " '" << term
               << "' is not a finite number: '" << value << "'";
      if (seen.count(term))
        LK_ERR << where << ": " << term_what << " '" << term
               << "' given twice for " << entry_what << " '" << e.name << "'";
      seen[term] = true;
      e.terms.emplace_back(term, w);
    }
    table.entries.push_back(e);
  }
  if (table.entries.empty())
    LK_ERR << source << ": no " << entry_what << " lines in file";
  return table;
}

WeightTable WeightTable::Read(const std::string &rxfilename,
                              const std::string &entry_what,
                              const std::string &term_what) {
  return Parse(ReadWholeFile(rxfilename), PrintableRxfilename(rxfilename),
               entry_what, term_what);
}

std::string WeightTable::Where(const WeightTableEntry &e) const {
  return source + ":" + std::to_string(e.line);
}

ShapeColumns MatchShapeColumns(const std::vector<std::string> &table_shapes,
                               const BscNames &input) {
  ShapeColumns m;
  std::set<std::string> used;
  for (const std::string &s : table_shapes) {
    const int32 c = input.Index(s);
    m.column.push_back(c);
    if (c < 0)
      m.missing.push_back(s);
    else
      ++m.num_used;
    used.insert(s);
  }
  for (const std::string &n : input.Names())
    if (!used.count(n)) m.ignored.push_back(n);
  return m;
}

}  // namespace lipkit

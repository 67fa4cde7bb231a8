// tree/context-dep.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "tree/context-dep.h"

#include <algorithm>

#include "base/log.h"
#include "util/io-funcs.h"
#include "util/kaldi-io.h"

namespace lipkit {

std::unique_ptr<EventMap> EventMap::Constant(int32 answer) {
  std::unique_ptr<EventMap> m(new EventMap);
  m->kind_ = kConstant;
  m->answer_ = answer;
  return m;
}

std::unique_ptr<EventMap> EventMap::Table(
    int32 key, std::vector<std::unique_ptr<EventMap>> table) {
  std::unique_ptr<EventMap> m(new EventMap);
  m->kind_ = kTable;
  m->key_ = key;
  m->table_ = std::move(table);
  return m;
}

std::unique_ptr<EventMap> EventMap::Split(int32 key, std::vector<int32> yes_set,
                                          std::unique_ptr<EventMap> yes,
                                          std::unique_ptr<EventMap> no) {
  std::unique_ptr<EventMap> m(new EventMap);
  m->kind_ = kSplit;
  m->key_ = key;
  std::sort(yes_set.begin(), yes_set.end());
  m->yes_set_ = std::move(yes_set);
  m->yes_ = std::move(yes);
  m->no_ = std::move(no);
  return m;
}

static bool LookUp(const EventType &event, int32 key, int32 *value) {
  auto it = std::lower_bound(
      event.begin(), event.end(), std::make_pair(key, INT32_MIN));
  if (it == event.end() || it->first != key) return false;
  *value = it->second;
  return true;
}

bool EventMap::Map(const EventType &event, int32 *answer) const {
  const EventMap *m = this;
  while (true) {
    if (m->kind_ == kConstant) {
      *answer = m->answer_;
      return true;
    }
    int32 value;
    if (!LookUp(event, m->key_, &value)) return false;
    if (m->kind_ == kTable) {
      if (value < 0 || value >= static_cast<int32>(m->table_.size()) ||
          !m->table_[value])
        return false;
      m = m->table_[value].get();
    } else {
      bool yes = std::binary_search(m->yes_set_.begin(), m->yes_set_.end(),
                                    value);
      m = yes ? m->yes_.get() : m->no_.get();
      if (!m) return false;
    }
  }
}

int32 EventMap::MaxResult() const {
  switch (kind_) {
    case kConstant:
      return answer_ + 1;
    case kTable: {
      int32 r = 0;
      for (const auto &t : table_)
        if (t) r = std::max(r, t->MaxResult());
      return r;
    }
    default:
      return std::max(yes_ ? yes_->MaxResult() : 0,
                      no_ ? no_->MaxResult() : 0);
  }
}

std::unique_ptr<EventMap> EventMap::Read(std::istream &is, bool binary) {
  std::string token;
  ReadToken(is, binary, &token);
  if (token == "NULL") return nullptr;
  if (token == "CE") {
    int32 answer;
    ReadBasicType(is, binary, &answer);
    return Constant(answer);
  }
  if (token == "TE") {
    int32 key, size;
    ReadBasicType(is, binary, &key);
    ReadBasicType(is, binary, &size);
    if (size < 0 || size > (1 << 24))
      LK_ERR << "EventMap: bad table size " << size;
    ExpectToken(is, binary, "(");
    std::vector<std::unique_ptr<EventMap>> table(size);
    for (int32 i = 0; i < size; ++i) table[i] = Read(is, binary);
    ExpectToken(is, binary, ")");
    return Table(key, std::move(table));
  }
  if (token == "SE") {
    int32 key;
    ReadBasicType(is, binary, &key);
    std::vector<int32> yes_set;
    ReadIntegerVector(is, binary, &yes_set);
    ExpectToken(is, binary, "{");
    std::unique_ptr<EventMap> yes = Read(is, binary);
    std::unique_ptr<EventMap> no = Read(is, binary);
    ExpectToken(is, binary, "}");
    return Split(key, yes_set, std::move(yes), std::move(no));
  }
  LK_ERR << "EventMap: expected CE, TE, SE or NULL, got '" << token << "'";
}

void EventMap::Write(std::ostream &os, bool binary, const EventMap *m) {
  if (!m) {
    WriteToken(os, binary, "NULL");
    return;
  }
  switch (m->kind_) {
    case kConstant:
      WriteToken(os, binary, "CE");
      WriteBasicType(os, binary, m->answer_);
      break;
    case kTable:
      WriteToken(os, binary, "TE");
      WriteBasicType(os, binary, m->key_);
      WriteBasicType(os, binary, static_cast<int32>(m->table_.size()));
      WriteToken(os, binary, "(");
      for (const auto &t : m->table_) Write(os, binary, t.get());
      WriteToken(os, binary, ")");
      if (!binary) os << "\n";
      break;
    case kSplit:
      WriteToken(os, binary, "SE");
      WriteBasicType(os, binary, m->key_);
      WriteIntegerVector(os, binary, m->yes_set_);
      WriteToken(os, binary, "{");
      Write(os, binary, m->yes_.get());
      Write(os, binary, m->no_.get());
      WriteToken(os, binary, "}");
      if (!binary) os << "\n";
      break;
  }
}

bool ContextDependency::Compute(const std::vector<int32> &phone_window,
                                int32 pdf_class, int32 *pdf_id) const {
  if (static_cast<int32>(phone_window.size()) != n_)
    LK_ERR << "ContextDependency: phone window of size " << phone_window.size()
           << ", expected " << n_;
  if (!to_pdf_) return false;
  EventType event;
  event.emplace_back(kPdfClass, pdf_class);
  for (int32 i = 0; i < n_; ++i) event.emplace_back(i, phone_window[i]);
  return to_pdf_->Map(event, pdf_id);
}

void ContextDependency::Read(std::istream &is, bool binary) {
  ExpectToken(is, binary, "ContextDependency");
  ReadBasicType(is, binary, &n_);
  ReadBasicType(is, binary, &p_);
  if (n_ <= 0 || p_ < 0 || p_ >= n_)
    LK_ERR << "ContextDependency: bad context width " << n_
           << " and central position " << p_;
  ExpectToken(is, binary, "ToPdf");
  to_pdf_ = EventMap::Read(is, binary);
  ExpectToken(is, binary, "EndContextDependency");
}

void ContextDependency::Write(std::ostream &os, bool binary) const {
  WriteToken(os, binary, "ContextDependency");
  WriteBasicType(os, binary, n_);
  WriteBasicType(os, binary, p_);
  WriteToken(os, binary, "ToPdf");
  EventMap::Write(os, binary, to_pdf_.get());
  WriteToken(os, binary, "EndContextDependency");
  if (!binary) os << "\n";
}

void ReadContextDependency(const std::string &rxfilename,
                           ContextDependency *ctx_dep) {
  bool binary;
  Input in(rxfilename, &binary);
  try {
    ctx_dep->Read(in.Stream(), binary);
  } catch (const Error &e) {
    LK_ERR << "Reading tree " << PrintableRxfilename(rxfilename) << ": "
           << e.message();
  }
}

ContextDependency MonophoneContextDependency(
    const std::vector<std::vector<int32>> &phone_sets,
    const std::vector<int32> &num_pdf_classes) {
  int32 max_phone = 0;
  for (const auto &set : phone_sets)
    for (int32 p : set) max_phone = std::max(max_phone, p);
  std::vector<std::unique_ptr<EventMap>> by_phone(max_phone + 1);
  int32 next_pdf = 0;
  for (const auto &set : phone_sets) {
    if (set.empty()) continue;
    int32 n = 0;
    for (int32 p : set) {
      if (p <= 0 || p >= static_cast<int32>(num_pdf_classes.size()))
        LK_ERR << "MonophoneContextDependency: no pdf classes for phone " << p;
      n = std::max(n, num_pdf_classes[p]);
    }
    int32 first_pdf = next_pdf;
    next_pdf += n;
    for (int32 p : set) {
      if (by_phone[p])
        LK_ERR << "MonophoneContextDependency: phone " << p
               << " is in two sets";
      std::vector<std::unique_ptr<EventMap>> classes;
      for (int32 c = 0; c < n; ++c)
        classes.push_back(EventMap::Constant(first_pdf + c));
      by_phone[p] = EventMap::Table(kPdfClass, std::move(classes));
    }
  }
  return ContextDependency(1, 0, EventMap::Table(0, std::move(by_phone)));
}

}  // namespace lipkit

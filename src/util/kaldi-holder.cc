// util/kaldi-holder.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "util/kaldi-holder.h"

#include <cctype>

#include "util/text-utils.h"

namespace lipkit {

namespace internal {

void ConsumeLineEnd(std::istream &is, const char *what) {
  std::streambuf *sb = is.rdbuf();
  while (true) {
    int c = sb->sgetc();
    if (c == std::char_traits<char>::eof()) return;
    if (c == '\n') {
      sb->sbumpc();
      return;
    }
    if (c == ' ' || c == '\t' || c == '\r') {
      sb->sbumpc();
      continue;
    }
    LK_ERR << "Reading " << what << " in text mode: expected end of line, got "
           << DescribeNextBytes(is);
  }
}

std::string ReadRestOfLine(std::istream &is) {
  std::string line;
  std::getline(is, line);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  is.clear(is.rdstate() & ~std::ios::failbit);
  return line;
}

}  // namespace internal

template <class B>
void BasicVectorHolder<B>::Write(std::ostream &os, bool binary, const T &t) {
  InitKaldiOutputStream(os, binary);
  if (binary) {
    WriteBasicType(os, binary, static_cast<int32>(t.size()));
    for (const B &x : t) WriteBasicType(os, binary, x);
  } else {
    for (const B &x : t) WriteBasicType(os, binary, x);
    os << '\n';
  }
}

template <class B>
void BasicVectorHolder<B>::Read(std::istream &is) {
  bool binary;
  InitKaldiInputStream(is, &binary);
  this->t_.clear();
  if (binary) {
    int32 n;
    ReadBasicType(is, true, &n);
    if (n < 0) LK_ERR << "Reading integer vector: impossible size " << n;
    this->t_.resize(n);
    for (int32 i = 0; i < n; i++) {
      try {
        ReadBasicType(is, true, &this->t_[i]);
      } catch (const Error &) {
        LK_ERR << "Reading vector of " << n << " elements: truncated at element "
               << i;
      }
    }
  } else {
    std::string line = internal::ReadRestOfLine(is);
    std::vector<std::string> fields;
    SplitStringToVector(line, " \t", true, &fields);
    this->t_.reserve(fields.size());
    for (const std::string &f : fields) {
      B x;
      bool ok;
      if constexpr (std::is_floating_point<B>::value)
        ok = ConvertStringToReal(f, &x);
      else
        ok = ConvertStringToInteger(f, &x);
      if (!ok) LK_ERR << "Reading vector in text mode: bad number '" << f << "'";
      this->t_.push_back(x);
    }
  }
}

template <class B>
void BasicVectorVectorHolder<B>::Write(std::ostream &os, bool binary,
                                       const T &t) {
  InitKaldiOutputStream(os, binary);
  if (binary) {
    WriteBasicType(os, binary, static_cast<int32>(t.size()));
    for (const auto &v : t) {
      WriteBasicType(os, binary, static_cast<int32>(v.size()));
      for (const B &x : v) WriteBasicType(os, binary, x);
    }
  } else {
    for (const auto &v : t) {
      for (const B &x : v) WriteBasicType(os, binary, x);
      os << "; ";
    }
    os << '\n';
  }
}

template <class B>
void BasicVectorVectorHolder<B>::Read(std::istream &is) {
  bool binary;
  InitKaldiInputStream(is, &binary);
  this->t_.clear();
  if (binary) {
    int32 n;
    ReadBasicType(is, true, &n);
    if (n < 0) LK_ERR << "Reading vector of vectors: impossible size " << n;
    this->t_.resize(n);
    for (int32 i = 0; i < n; i++) {
      int32 m;
      ReadBasicType(is, true, &m);
      if (m < 0) LK_ERR << "Reading vector of vectors: impossible size " << m;
      this->t_[i].resize(m);
      for (int32 j = 0; j < m; j++) ReadBasicType(is, true, &this->t_[i][j]);
    }
  } else {
    std::string line = internal::ReadRestOfLine(is);
    std::vector<std::string> fields;
    SplitStringToVector(line, " \t", true, &fields);
    std::vector<B> cur;
    for (const std::string &f : fields) {
      if (f == ";") {
        this->t_.push_back(cur);
        cur.clear();
        continue;
      }
      B x;
      if (!ConvertStringToInteger(f, &x))
        LK_ERR << "Reading vector of vectors: bad number '" << f << "'";
      cur.push_back(x);
    }
    if (!cur.empty())
      LK_ERR << "Reading vector of vectors: missing final ';' in '" << line
             << "'";
  }
}

template class BasicVectorHolder<int32>;
template class BasicVectorVectorHolder<int32>;

void TokenHolder::Write(std::ostream &os, bool binary, const T &t) {
  (void)binary;  // tokens are the same in both modes
  if (!IsToken(t)) LK_ERR << "Invalid token '" << t << "'";
  os << t << '\n';
}

void TokenHolder::Read(std::istream &is) {
  std::string line = internal::ReadRestOfLine(is);
  Trim(&line);
  if (!IsToken(line))
    LK_ERR << "Reading token: expected one token, got '" << line << "'";
  t_ = line;
}

void TokenVectorHolder::Write(std::ostream &os, bool binary, const T &t) {
  (void)binary;
  for (size_t i = 0; i < t.size(); i++) {
    if (!IsToken(t[i])) LK_ERR << "Invalid token '" << t[i] << "'";
    os << t[i] << (i + 1 < t.size() ? " " : "");
  }
  os << '\n';
}

void TokenVectorHolder::Read(std::istream &is) {
  std::string line = internal::ReadRestOfLine(is);
  SplitStringToVector(line, " \t", true, &t_);
}

void LineHolder::Write(std::ostream &os, bool binary, const T &t) {
  (void)binary;
  if (t.find('\n') != std::string::npos)
    LK_ERR << "Line holder: value contains a newline";
  os << t << '\n';
}

void LineHolder::Read(std::istream &is) {
  t_ = internal::ReadRestOfLine(is);
  Trim(&t_);
}

}  // namespace lipkit

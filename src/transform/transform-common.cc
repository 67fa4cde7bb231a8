// transform/transform-common.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "transform/transform-common.h"

#include <cmath>
#include <sstream>
#include <unordered_map>

#include "base/log.h"
#include "hmm/alignment-utils.h"
#include "util/io-funcs.h"
#include "util/kaldi-table.h"

namespace lipkit {

void ComposeTransforms(const MatrixF &a, const MatrixF &b, bool b_is_affine,
                       MatrixF *c) {
  if (a.size() == 0 || b.size() == 0)
    LK_ERR << "Cannot compose empty transforms (a is " << a.rows() << " x "
           << a.cols() << ", b is " << b.rows() << " x " << b.cols() << ")";
  if (!a.allFinite() || !b.allFinite())
    LK_ERR << "Cannot compose transforms with NaN or infinite elements";
  if (a.cols() == b.rows()) {
    *c = (a.cast<double>() * b.cast<double>()).cast<float>();
    return;
  }
  if (a.cols() != b.rows() + 1)
    LK_ERR << "Cannot compose transforms: a is " << a.rows() << " x "
           << a.cols() << ", b is " << b.rows() << " x " << b.cols()
           << "; a needs " << b.rows() << " columns (linear) or "
           << b.rows() + 1 << " (affine)";
  // a is affine: b gets the extra row [0 ... 0 1] so the offset of a
  // survives, and a zero offset column first if b is linear.
  const Eigen::Index cols = b_is_affine ? b.cols() : b.cols() + 1;
  MatrixD b_ext = MatrixD::Zero(b.rows() + 1, cols);
  b_ext.topLeftCorner(b.rows(), b.cols()) = b.cast<double>();
  b_ext(b.rows(), cols - 1) = 1.0;
  *c = (a.cast<double>() * b_ext).cast<float>();
}

void TransformAmMeans(const MatrixF &transform, AmDiagGmm *am) {
  const int32 dim = am->Dim();
  if (transform.rows() != dim ||
      (transform.cols() != dim && transform.cols() != dim + 1))
    LK_ERR << "Transform is " << transform.rows() << " x " << transform.cols()
           << " but the model has dimension " << dim << " (expected " << dim
           << " x " << dim << " or " << dim << " x " << dim + 1 << ")";
  if (!transform.allFinite())
    LK_ERR << "Transform has NaN or infinite elements";
  const MatrixD a = transform.leftCols(dim).cast<double>();
  VectorD b = VectorD::Zero(dim);
  if (transform.cols() == dim + 1) b = transform.col(dim).cast<double>();
  for (int32 p = 0; p < am->NumPdfs(); ++p) {
    DiagGmm &gmm = am->GetPdf(p);
    MatrixD means, vars;
    gmm.GetMeans(&means);
    gmm.GetVars(&vars);
    MatrixD new_means = means * a.transpose();
    new_means.rowwise() += b.transpose();
    gmm.SetParams(gmm.weights().cast<double>(), new_means, vars);
  }
}

void SilenceWeightOptions::Register(OptionsItf *opts) {
  opts->Register("silence-phones", &silence_phones,
                 "Colon-separated list of silence phone ids, e.g. 1:2:3; "
                 "their frames are weighted by --silence-weight");
  opts->Register("silence-weight", &silence_weight,
                 "Weight of frames of silence phones (1.0: no effect, 0.0: "
                 "leave them out)");
}

std::set<int32> SilenceWeightOptions::PhoneSet() const {
  std::set<int32> phones;
  if (silence_phones.empty()) return phones;
  std::stringstream ss(silence_phones);
  std::string item;
  while (std::getline(ss, item, ':')) {
    char *end = nullptr;
    long v = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || v <= 0)
      LK_ERR << "--silence-phones=" << silence_phones
             << ": expected a colon-separated list of positive phone ids, "
                "got '" << item << "'";
    phones.insert(static_cast<int32>(v));
  }
  return phones;
}

void SilenceWeightOptions::Validate() const {
  PhoneSet();
  if (!(silence_weight >= 0.0f))
    LK_ERR << "--silence-weight must be >= 0, got " << silence_weight;
}

std::string SilenceWeightOptions::ToString() const {
  std::ostringstream os;
  os << "--silence-phones=" << silence_phones
     << " --silence-weight=" << silence_weight;
  return os.str();
}

bool GroupFramesByPdf(const TransitionModel &tm, const MatrixF &feats,
                      const std::vector<int32> &alignment,
                      const std::set<int32> &silence_phones,
                      float silence_weight, std::vector<PdfFrames> *groups,
                      std::string *error) {
  groups->clear();
  if (static_cast<Eigen::Index>(alignment.size()) != feats.rows()) {
    *error = "alignment has " + std::to_string(alignment.size()) +
             " frames, features " + std::to_string(feats.rows());
    return false;
  }
  if (!CheckAlignment(tm, alignment, error)) return false;
  for (Eigen::Index t = 0; t < feats.rows(); ++t) {
    if (!feats.row(t).allFinite()) {
      *error = "frame " + std::to_string(t) +
               " of the features is not finite (NaN or inf)";
      return false;
    }
  }
  std::unordered_map<int32, size_t> index;
  std::vector<std::vector<float>> weights;
  for (size_t t = 0; t < alignment.size(); ++t) {
    const int32 tid = alignment[t];
    float w = silence_phones.count(tm.TransitionIdToPhone(tid))
                  ? silence_weight
                  : 1.0f;
    if (w == 0.0f) continue;
    const int32 pdf = tm.TransitionIdToPdf(tid);
    auto it = index.find(pdf);
    if (it == index.end()) {
      it = index.emplace(pdf, groups->size()).first;
      groups->emplace_back();
      groups->back().pdf = pdf;
      weights.emplace_back();
    }
    (*groups)[it->second].frames.push_back(static_cast<int32>(t));
    weights[it->second].push_back(w);
  }
  for (size_t g = 0; g < groups->size(); ++g) {
    PdfFrames &pf = (*groups)[g];
    pf.feats.resize(static_cast<Eigen::Index>(pf.frames.size()), feats.cols());
    pf.weights.resize(static_cast<Eigen::Index>(pf.frames.size()));
    for (size_t i = 0; i < pf.frames.size(); ++i) {
      pf.feats.row(i) = feats.row(pf.frames[i]);
      pf.weights(i) = weights[g][i];
    }
  }
  return true;
}

void WritePackedSymmetric(std::ostream &os, bool binary, const MatrixD &m) {
  LK_ASSERT(m.rows() == m.cols());
  const int32 n = static_cast<int32>(m.rows());
  if (binary) {
    WriteToken(os, binary, "DP");
    WriteBasicType(os, binary, n);
    std::vector<double> packed;
    packed.reserve(static_cast<size_t>(n) * (n + 1) / 2);
    for (int32 i = 0; i < n; ++i)
      for (int32 j = 0; j <= i; ++j) packed.push_back(m(i, j));
    os.write(reinterpret_cast<const char *>(packed.data()),
             static_cast<std::streamsize>(packed.size() * sizeof(double)));
  } else if (n == 0) {
    os << "[ ]\n";
  } else {
    os << "[\n";
    for (int32 i = 0; i < n; ++i) {
      for (int32 j = 0; j <= i; ++j) WriteBasicType(os, binary, m(i, j));
      os << (i == n - 1 ? "]\n" : "\n");
    }
  }
  if (!os.good()) LK_ERR << "Failed to write a packed symmetric matrix";
}

void ReadPackedSymmetric(std::istream &is, bool binary, MatrixD *m) {
  if (binary) {
    std::string token;
    ReadToken(is, binary, &token);
    if (token != "DP" && token != "FP")
      LK_ERR << "Reading a packed symmetric matrix: expected FP or DP, got '"
             << token << "'";
    int32 n;
    ReadBasicType(is, binary, &n);
    if (n < 0 || n > 100000)
      LK_ERR << "Reading a packed symmetric matrix: bad size " << n;
    const size_t num = static_cast<size_t>(n) * (n + 1) / 2;
    std::vector<double> packed(num);
    if (token == "DP") {
      is.read(reinterpret_cast<char *>(packed.data()),
              static_cast<std::streamsize>(num * sizeof(double)));
    } else {
      std::vector<float> f(num);
      is.read(reinterpret_cast<char *>(f.data()),
              static_cast<std::streamsize>(num * sizeof(float)));
      for (size_t k = 0; k < num; ++k) packed[k] = f[k];
    }
    if (static_cast<size_t>(is.gcount()) !=
        num * (token == "DP" ? sizeof(double) : sizeof(float)))
      LK_ERR << "Reading " << token << ": truncated: expected " << n << " x "
             << n << " packed values (" << num << "), got end of file";
    m->resize(n, n);
    size_t k = 0;
    for (int32 i = 0; i < n; ++i)
      for (int32 j = 0; j <= i; ++j, ++k) (*m)(i, j) = (*m)(j, i) = packed[k];
    return;
  }
  std::string tok;
  if (!(is >> tok) || tok.empty() || tok[0] != '[')
    LK_ERR << "Reading a packed symmetric matrix in text mode: expected '['";
  std::vector<double> vals;
  std::string rest = tok.substr(1);
  bool closed = false;
  while (!closed) {
    if (rest.empty()) {
      if (!(is >> rest))
        LK_ERR << "Reading a packed symmetric matrix in text mode: end of "
                  "file before ']' after " << vals.size() << " values";
    }
    const size_t close = rest.find(']');
    std::string num = rest.substr(0, close);
    if (!num.empty()) {
      char *end = nullptr;
      const double v = std::strtod(num.c_str(), &end);
      if (*end != '\0')
        LK_ERR << "Reading a packed symmetric matrix in text mode: bad "
                  "number '" << num << "'";
      vals.push_back(v);
    }
    if (close != std::string::npos) closed = true;
    rest.clear();
  }
  int32 n = 0;
  while (static_cast<size_t>(n) * (n + 1) / 2 < vals.size()) ++n;
  if (static_cast<size_t>(n) * (n + 1) / 2 != vals.size())
    LK_ERR << "Reading a packed symmetric matrix in text mode: " << vals.size()
           << " values is not a triangle n (n + 1) / 2";
  m->resize(n, n);
  size_t k = 0;
  for (int32 i = 0; i < n; ++i)
    for (int32 j = 0; j <= i; ++j, ++k) (*m)(i, j) = (*m)(j, i) = vals[k];
}

bool IsTableSpecifier(const std::string &name) {
  std::string rx;
  return ClassifyRspecifier(name, &rx, nullptr) != RspecifierType::kNone;
}

}  // namespace lipkit

// nnet/nnet-nnet.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
// GCC 12 reports -Wmaybe-uninitialized inside its own AVX-512 intrinsics
// when Eigen's packet code is inlined (a compiler false positive).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "nnet/nnet-nnet.h"

#include <sstream>

#include "base/log.h"
#include "util/io-funcs.h"
#include "util/kaldi-io.h"

namespace lipkit {

template <typename Real>
Nnet<Real>::Nnet(const Nnet &other) {
  *this = other;
}

template <typename Real>
Nnet<Real> &Nnet<Real>::operator=(const Nnet &other) {
  if (this == &other) return *this;
  components_.clear();
  for (const auto &c : other.components_) components_.push_back(c->Copy());
  activations_.clear();
  diffs_.clear();
  return *this;
}

template <typename Real>
const Component<Real> &Nnet<Real>::GetComponent(int32 c) const {
  LK_ASSERT(c >= 0 && c < NumComponents());
  return *components_[c];
}

template <typename Real>
Component<Real> &Nnet<Real>::GetComponent(int32 c) {
  LK_ASSERT(c >= 0 && c < NumComponents());
  return *components_[c];
}

template <typename Real>
void Nnet<Real>::AppendComponent(std::unique_ptr<Component<Real>> c) {
  InsertComponent(NumComponents(), std::move(c));
}

template <typename Real>
void Nnet<Real>::InsertComponent(int32 pos,
                                 std::unique_ptr<Component<Real>> c) {
  if (pos < 0 || pos > NumComponents())
    LK_ERR << "Cannot insert a component at position " << pos
           << " of a network with " << NumComponents() << " components";
  if (pos > 0 && components_[pos - 1]->OutputDim() != c->InputDim())
    LK_ERR << "Component " << c->Type() << " has input dim " << c->InputDim()
           << " but component " << pos - 1 << " outputs "
           << components_[pos - 1]->OutputDim();
  if (pos < NumComponents() &&
      components_[pos]->InputDim() != c->OutputDim())
    LK_ERR << "Component " << c->Type() << " has output dim "
           << c->OutputDim() << " but component " << pos << " expects "
           << components_[pos]->InputDim();
  components_.insert(components_.begin() + pos, std::move(c));
}

template <typename Real>
void Nnet<Real>::RemoveComponent(int32 c) {
  if (c < 0 || c >= NumComponents())
    LK_ERR << "No component " << c << " in a network of " << NumComponents();
  components_.erase(components_.begin() + c);
}

template <typename Real>
void Nnet<Real>::AppendNnet(const Nnet &other) {
  for (const auto &c : other.components_) AppendComponent(c->Copy());
}

template <typename Real>
int32 Nnet<Real>::InputDim() const {
  return components_.empty() ? 0 : components_.front()->InputDim();
}

template <typename Real>
int32 Nnet<Real>::OutputDim() const {
  return components_.empty() ? 0 : components_.back()->OutputDim();
}

template <typename Real>
int32 Nnet<Real>::DimAt(int32 c) const {
  LK_ASSERT(c >= 0 && c <= NumComponents());
  return c == 0 ? InputDim() : components_[c - 1]->OutputDim();
}

template <typename Real>
int32 Nnet<Real>::FrameLocalBegin() const {
  int32 b = 0;
  for (int32 c = 0; c < NumComponents(); c++)
    if (!components_[c]->IsFrameLocal()) b = c + 1;
  return b;
}

template <typename Real>
void Nnet<Real>::Feedforward(const Mat &in, Mat *out, int32 begin,
                             int32 end) const {
  if (end < 0) end = NumComponents();
  LK_ASSERT(begin >= 0 && begin <= end && end <= NumComponents());
  if (in.cols() != DimAt(begin))
    LK_ERR << "Input has dim " << in.cols() << ", the network expects "
           << DimAt(begin);
  if (begin == end) {
    *out = in;
    return;
  }
  const Mat *cur = &in;
  for (int32 c = begin; c < end; c++) {
    Mat *dst = (c == end - 1) ? out : &scratch_[(c - begin) % 2];
    components_[c]->Propagate(*cur, dst);
    cur = dst;
  }
}

template <typename Real>
const typename Nnet<Real>::Mat &Nnet<Real>::Propagate(const Mat &in,
                                                      int32 begin) {
  const int32 n = NumComponents();
  LK_ASSERT(begin >= 0 && begin <= n);
  if (in.cols() != DimAt(begin))
    LK_ERR << "Input has dim " << in.cols() << ", the network expects "
           << DimAt(begin);
  if (static_cast<int32>(activations_.size()) != n + 1) {
    activations_.resize(n + 1);
    diffs_.resize(n + 1);
  }
  prop_begin_ = begin;
  activations_[begin] = in;
  for (int32 c = begin; c < n; c++)
    components_[c]->Propagate(activations_[c], &activations_[c + 1]);
  return activations_[n];
}

template <typename Real>
void Nnet<Real>::Backprop(const Mat &out_diff, int32 end,
                          const SgdOptions &opts) {
  LK_ASSERT(end > prop_begin_ && end <= NumComponents() &&
            static_cast<int32>(activations_.size()) == NumComponents() + 1);
  // lowest[c]: some trainable component lies in [prop_begin_, c).
  int32 lowest_trainable = -1;
  for (int32 c = prop_begin_; c < end; c++) {
    auto *u = dynamic_cast<UpdatableComponent<Real> *>(components_[c].get());
    if (u && !u->IsFrozen()) {
      lowest_trainable = c;
      break;
    }
  }
  if (lowest_trainable < 0) return;
  const Mat *diff = &out_diff;
  for (int32 c = end - 1; c >= lowest_trainable; c--) {
    Component<Real> &comp = *components_[c];
    // The input derivative uses the weights before this step's update.
    if (c > lowest_trainable)
      comp.Backprop(activations_[c], activations_[c + 1], *diff, &diffs_[c]);
    if (comp.IsUpdatable()) {
      auto &u = static_cast<UpdatableComponent<Real> &>(comp);
      if (!u.IsFrozen()) u.Update(activations_[c], *diff, opts);
    }
    diff = &diffs_[c];
  }
}

template <typename Real>
int32 Nnet<Real>::NumParams() const {
  int32 n = 0;
  for (const auto &c : components_)
    if (c->IsUpdatable())
      n += static_cast<const UpdatableComponent<Real> &>(*c).NumParams();
  return n;
}

template <typename Real>
void Nnet<Real>::GetParams(Vec *params) const {
  params->resize(NumParams());
  int32 off = 0;
  Vec p;
  for (const auto &c : components_) {
    if (!c->IsUpdatable()) continue;
    static_cast<const UpdatableComponent<Real> &>(*c).GetParams(&p);
    params->segment(off, p.size()) = p;
    off += p.size();
  }
}

template <typename Real>
void Nnet<Real>::SetParams(const Vec &params) {
  if (params.size() != NumParams())
    LK_ERR << "Parameter vector has dim " << params.size() << ", expected "
           << NumParams();
  int32 off = 0;
  for (auto &c : components_) {
    if (!c->IsUpdatable()) continue;
    auto &u = static_cast<UpdatableComponent<Real> &>(*c);
    u.SetParams(params.segment(off, u.NumParams()));
    off += u.NumParams();
  }
}

template <typename Real>
void Nnet<Real>::ResetMomentum() {
  for (auto &c : components_)
    if (c->IsUpdatable())
      static_cast<UpdatableComponent<Real> &>(*c).ResetMomentum();
}

template <typename Real>
void Nnet<Real>::SetFrozen(int32 c, bool frozen) {
  if (c < 0 || c >= NumComponents())
    LK_ERR << "No component " << c << " in a network of " << NumComponents();
  if (!components_[c]->IsUpdatable())
    LK_ERR << "Component " << c << " (" << components_[c]->Type()
           << ") has no parameters to freeze";
  static_cast<UpdatableComponent<Real> &>(*components_[c]).SetFrozen(frozen);
}

template <typename Real>
void Nnet<Real>::Check() const {
  for (int32 c = 1; c < NumComponents(); c++)
    if (components_[c - 1]->OutputDim() != components_[c]->InputDim())
      LK_ERR << "Component " << c - 1 << " (" << components_[c - 1]->Type()
             << ") outputs dim " << components_[c - 1]->OutputDim()
             << " but component " << c << " (" << components_[c]->Type()
             << ") expects " << components_[c]->InputDim();
  int32 b = FrameLocalBegin();
  for (int32 c = 0; c < b; c++)
    if (components_[c]->IsUpdatable() &&
        !static_cast<const UpdatableComponent<Real> &>(*components_[c])
             .IsFrozen())
      LK_ERR << "Component " << c << " (" << components_[c]->Type()
             << ") is trainable but precedes a whole-utterance component; "
             << "freeze it or move it after the splice";
}

template <typename Real>
std::string Nnet<Real>::Info() const {
  std::ostringstream os;
  os << "num-components " << NumComponents() << "\n"
     << "input-dim " << InputDim() << "\n"
     << "output-dim " << OutputDim() << "\n"
     << "num-params " << NumParams() << "\n"
     << "frame-local-begin " << FrameLocalBegin() << "\n";
  for (int32 c = 0; c < NumComponents(); c++)
    os << "component " << c << " : " << components_[c]->Info() << "\n";
  return os.str();
}

template <typename Real>
void Nnet<Real>::Read(std::istream &is, bool binary) {
  components_.clear();
  ExpectToken(is, binary, "<Nnet>");
  int32 version = 0;
  if (PeekToken(is, binary) == "<Version>") {
    ExpectToken(is, binary, "<Version>");
    ReadBasicType(is, binary, &version);
  }
  if (version != kVersion)
    LK_ERR << "Model version " << version << " is not supported (expected "
           << kVersion << ")";
  while (true) {
    std::unique_ptr<Component<Real>> c = Component<Real>::Read(is, binary);
    if (!c) break;
    components_.push_back(std::move(c));
  }
  activations_.clear();
  diffs_.clear();
  Check();
}

template <typename Real>
void Nnet<Real>::Write(std::ostream &os, bool binary) const {
  WriteToken(os, binary, "<Nnet>");
  WriteToken(os, binary, "<Version>");
  WriteBasicType(os, binary, kVersion);
  if (!binary) os << '\n';
  for (const auto &c : components_) c->Write(os, binary);
  WriteToken(os, binary, "</Nnet>");
  if (!binary) os << '\n';
}

template <typename Real>
void Nnet<Real>::Read(const std::string &rxfilename) {
  bool binary;
  Input ki(rxfilename, &binary);
  try {
    Read(ki.Stream(), binary);
  } catch (const Error &e) {
    LK_ERR << "Reading model " << PrintableRxfilename(rxfilename) << ": "
           << e.message();
  }
}

template <typename Real>
void Nnet<Real>::Write(const std::string &wxfilename, bool binary) const {
  WriteKaldiObjectAtomic(wxfilename, binary,
                         [&](std::ostream &os) { Write(os, binary); });
}

template class Nnet<float>;
template class Nnet<double>;

}  // namespace lipkit

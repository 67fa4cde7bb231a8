// nnet/nnet-proto.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "nnet/nnet-proto.h"

#include <sstream>

#include "base/log.h"

namespace lipkit {

template <typename Real>
void InitNnetFromProto(std::istream &is, const std::string &where,
                       uint32 seed, Nnet<Real> *nnet) {
  *nnet = Nnet<Real>();
  GaussRandom rng(seed);
  std::string line;
  int32 line_no = 0;
  bool ended = false;
  while (std::getline(is, line)) {
    line_no++;
    size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream ls(line);
    std::string first;
    ls >> first;
    if (first == "<NnetProto>") continue;
    if (first == "</NnetProto>") {
      ended = true;
      continue;
    }
    std::ostringstream loc;
    loc << where << " line " << line_no;
    if (ended) LK_ERR << loc.str() << ": text after </NnetProto>";
    ProtoLine p(line, loc.str());
    std::unique_ptr<Component<Real>> c =
        Component<Real>::NewFromProto(&p, nnet->OutputDim() > 0
                                              ? nnet->OutputDim() : -1,
                                      &rng);
    if (nnet->NumComponents() > 0 && c->InputDim() != nnet->OutputDim())
      LK_ERR << loc.str() << ": <InputDim> " << c->InputDim()
             << " does not match the previous output dim "
             << nnet->OutputDim();
    nnet->AppendComponent(std::move(c));
  }
  if (nnet->NumComponents() == 0)
    LK_ERR << "Prototype " << where << " has no components";
  nnet->Check();
}

template void InitNnetFromProto<float>(std::istream &, const std::string &,
                                       uint32, Nnet<float> *);
template void InitNnetFromProto<double>(std::istream &, const std::string &,
                                        uint32, Nnet<double> *);

}  // namespace lipkit

// nnet/nnet-proto.h -- building a network from a prototype.
//
// A prototype is a text file with one component per line, optionally
// between "<NnetProto>" and "</NnetProto>" lines; '#' starts a comment.
// Each line is a type token followed by <Key> value pairs:
//
//   <GlobalNormalize> <InputDim> 40
//   <Splice> <LeftContext> 10 <RightContext> 10          (or <Offsets> -1,0,1)
//   <TimeFreqConvolution> <NumFrames> 21 <PatchBins> 8 <PatchStep> 1 <NumFilters> 128
//   <Selu>
//   <AffineTransform> <OutputDim> 1024
//   <LinearTransform> <OutputDim> 512
//   <Softmax>
//
// <InputDim> defaults to the previous component's output; <OutputDim> is
// computed where the type fixes it (Splice, convolution, element-wise).
// Weighted components take <ParamStddev> (default 1/sqrt(fan-in)),
// <BiasMean>, <BiasRange>, <LearnRateCoef>, <BiasLearnRateCoef>; the
// convolution also <NumBins> (default input-dim / <NumFrames>).  Unknown
// keys are errors.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_NNET_NNET_PROTO_H_
#define LIPKIT_NNET_NNET_PROTO_H_

#include <istream>
#include <string>

#include "nnet/nnet-nnet.h"

namespace lipkit {

/// Builds *nnet from a prototype read from `is` (`where` names it in
/// errors, e.g. the file name), initialising parameters from `seed`.
template <typename Real>
void InitNnetFromProto(std::istream &is, const std::string &where,
                       uint32 seed, Nnet<Real> *nnet);

}  // namespace lipkit

#endif  // LIPKIT_NNET_NNET_PROTO_H_

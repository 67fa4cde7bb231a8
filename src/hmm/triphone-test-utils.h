// hmm/triphone-test-utils.h -- a small hand-built triphone tree shared by
// the unit tests of the graphs, the aligner and the alignment conversion.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_HMM_TRIPHONE_TEST_UTILS_H_
#define LIPKIT_HMM_TRIPHONE_TEST_UTILS_H_

#include <memory>
#include <utility>
#include <vector>

#include "hmm/hmm-topology.h"
#include "tree/context-dep.h"

namespace lipkit {

/// Phones 1..3 are 3-state, phone 4 is the 5-state silence.
inline HmmTopology MakeTriphoneTestTopo() {
  return MakeStandardTopology({1, 2, 3}, {4});
}

/// A width-3 tree (left, phone, right) for MakeTriphoneTestTopo in which
/// phones 1..3 depend on their context: pdf class 0 on whether the left
/// phone is silence (4), class 1 on whether the right phone is 1, class 2
/// on whether the right phone is the utterance end (0) or silence.
/// Silence is context-independent, as in Kaldi's trees.  Every leaf is
/// its own pdf (23 pdfs).
inline ContextDependency MakeTriphoneTestTree() {
  int32 next = 0;
  auto leaf = [&]() { return EventMap::Constant(next++); };
  std::vector<std::unique_ptr<EventMap>> by_phone;
  by_phone.push_back(nullptr);
  for (int32 p = 1; p <= 3; ++p) {
    std::vector<std::unique_ptr<EventMap>> by_class;
    auto a = leaf();
    auto b = leaf();
    by_class.push_back(EventMap::Split(0, {4}, std::move(a), std::move(b)));
    a = leaf();
    b = leaf();
    by_class.push_back(EventMap::Split(2, {1}, std::move(a), std::move(b)));
    a = leaf();
    b = leaf();
    by_class.push_back(EventMap::Split(2, {0, 4}, std::move(a), std::move(b)));
    by_phone.push_back(EventMap::Table(kPdfClass, std::move(by_class)));
  }
  std::vector<std::unique_ptr<EventMap>> sil;
  for (int32 c = 0; c < 5; ++c) sil.push_back(leaf());
  by_phone.push_back(EventMap::Table(kPdfClass, std::move(sil)));
  return ContextDependency(3, 1, EventMap::Table(1, std::move(by_phone)));
}

}  // namespace lipkit

#endif  // LIPKIT_HMM_TRIPHONE_TEST_UTILS_H_

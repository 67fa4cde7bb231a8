// hmm/alignment-utils.h -- conversions of alignments (transition-ids per
// frame): to pdfs, to phones and CTM segments, to another frame rate, and
// the show-alignments display.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_HMM_ALIGNMENT_UTILS_H_
#define LIPKIT_HMM_ALIGNMENT_UTILS_H_

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "hmm/transition-model.h"

namespace lipkit {

/// Reads the transition model at the start of a model file (as Kaldi's
/// ali-to-pdf does: the acoustic model after it is not read).
void ReadTransitionModel(const std::string &rxfilename, TransitionModel *tm);

/// Checks every value is a transition-id of tm; on failure sets *error to
/// name the first bad frame.
bool CheckAlignment(const TransitionModel &tm, const std::vector<int32> &ali,
                    std::string *error);

/// Phones of an alignment with their lengths in frames, one per phone
/// instance (SplitToPhones).  False if the alignment is not whole phones.
bool AlignmentToPhones(const TransitionModel &tm, const std::vector<int32> &ali,
                       std::vector<std::pair<int32, int32>> *phone_lengths);

/// Resamples any per-frame sequence from in_rate to out_rate frames per
/// second.  Frame i of a sequence at rate r covers [i/r, (i+1)/r); output
/// frame j takes the input frame that contains its centre (j + 0.5)/out_rate,
/// and there are as many output frames as centres before the end of the
/// input.  Integer rates use exact integer arithmetic.
void ResampleAlignment(const std::vector<int32> &in, double in_rate,
                       double out_rate, std::vector<int32> *out);
/// Number of output frames ResampleAlignment gives for num_frames input
/// frames.
int64 ResampledLength(int64 num_frames, double in_rate, double out_rate);

/// Reads a symbol table ("<symbol> <id>" lines, e.g. phones.txt).
void ReadSymbolTable(const std::string &rxfilename,
                     std::map<int32, std::string> *id2sym);

/// Kaldi's show-alignments text for one utterance: a line of bracketed
/// transition-ids per phone, a line of phone names aligned with it, and a
/// blank line.
std::string FormatAlignment(const TransitionModel &tm,
                            const std::map<int32, std::string> &phone_names,
                            const std::string &key,
                            const std::vector<int32> &ali);

}  // namespace lipkit

#endif  // LIPKIT_HMM_ALIGNMENT_UTILS_H_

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
#include "tree/context-dep.h"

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

/// True if the two topologies have the same phones and, per phone, the
/// same states, pdf classes and transition destinations (probabilities
/// may differ: they are re-estimated).  Otherwise *why names the first
/// difference.
bool SameTopologyStructure(const HmmTopology &a, const HmmTopology &b,
                           std::string *why);

/// Kaldi's ConvertAlignment: the same phones and the same frames per HMM
/// state and transition, in the new model.  Each frame's transition-id is
/// replaced by the new model's transition-id of (phone, hmm-state, the pdf
/// `new_tree` gives the state in the phone's context along the alignment
/// (0 at the utterance edges), transition index).  The topologies must
/// have the same structure (SameTopologyStructure; the caller checks).
/// False with *error set if the old alignment has values that are not
/// transition-ids, does not split into whole phones, or the new tree or
/// model lacks a pdf or transition-state.
bool ConvertAlignment(const TransitionModel &old_tm,
                      const TransitionModel &new_tm,
                      const ContextDependency &new_tree,
                      const std::vector<int32> &old_alignment,
                      std::vector<int32> *new_alignment, std::string *error);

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

// nnet/nnet-parallel.h -- the network's own thread team.
//
// A minibatch step of the paper's AM is about 50 matrix products and
// element-wise passes of 0.1-5 ms each.  Left to OpenBLAS's own threads,
// every product wakes its workers and parks them again with sched_yield and
// futex calls (costly under a hypervisor), and every element-wise pass in
// between runs on one core while the other spins.  Instead the network
// keeps OpenBLAS single-threaded and splits the work itself: a fixed team of
// threads that wait for the next job by spinning on an atomic counter (then
// sleeping, if nothing comes for a while), each product cut into one block
// of output columns (or rows) per thread, and the element-wise passes cut by
// rows.  Chunk boundaries depend only on the sizes and the team size, and
// each output element is computed by the same single-threaded code
// whichever chunk holds it, so results do not depend on timing.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_NNET_NNET_PARALLEL_H_
#define LIPKIT_NNET_NNET_PARALLEL_H_

#include <functional>

#include "base/types.h"

namespace lipkit {

/// Sets the team size (>= 1).  The calling thread is member 0; n - 1
/// worker threads are started (or stopped) here.  Not thread-safe: called
/// from the main thread, before or between computations.
void SetTeamSize(int32 n);
/// The current team size (1 until SetTeamSize is called).
int32 TeamSize();

/// Runs fn(begin, end) on each of the team's threads for the contiguous
/// chunks of [0, n) (chunk sizes multiples of `align` except the last),
/// and returns when all are done.  Runs fn(0, n) on the calling thread when
/// the team has one member, n < 2 * min_chunk, or the call is nested inside
/// another ParallelFor.  An exception thrown by fn is rethrown here (the
/// first one, after every chunk has finished).
void ParallelFor(int64 n, int64 align, int64 min_chunk,
                 const std::function<void(int64, int64)> &fn);

/// The smallest element-wise chunk worth handing to another thread.
constexpr int64 kTeamMinElements = 32768;

/// ParallelFor over the rows of a dense rows x cols matrix, in chunks of at
/// least kTeamMinElements elements.
inline void ParallelRows(int64 rows, int64 cols,
                         const std::function<void(int64, int64)> &fn) {
  const int64 min_rows =
      cols > 0 ? (kTeamMinElements - 1 + cols) / cols : rows;
  ParallelFor(rows, 1, min_rows, fn);
}

/// ParallelFor over the n elements of a flat array, in chunks of at least
/// kTeamMinElements that start on 64-element (cache-line) boundaries.
inline void ParallelElements(int64 n,
                             const std::function<void(int64, int64)> &fn) {
  ParallelFor(n, 64, kTeamMinElements, fn);
}

/// The chunk [*begin, *end) of [0, n) that ParallelFor gives member `part`
/// of `parts` (exposed for tests).
void TeamChunk(int64 n, int64 align, int32 part, int32 parts, int64 *begin,
               int64 *end);

}  // namespace lipkit

#endif  // LIPKIT_NNET_NNET_PARALLEL_H_

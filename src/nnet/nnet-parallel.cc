// nnet/nnet-parallel.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "nnet/nnet-parallel.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define LK_CPU_RELAX() _mm_pause()
#else
#define LK_CPU_RELAX() std::this_thread::yield()
#endif

#include "base/log.h"

namespace lipkit {

namespace {

// How long an idle worker spins before it sleeps on the condition variable.
// Jobs within a minibatch come microseconds apart; reading and shuffling
// the next block of utterances takes milliseconds, and a sleeping worker
// then costs one futex wake-up.
constexpr std::chrono::microseconds kSpinTime(300);

thread_local bool in_team_job = false;

class Team {
 public:
  ~Team() { Resize(1); }
  int32 size() const { return static_cast<int32>(workers_.size()) + 1; }

  void Resize(int32 n) {
    if (n == size()) return;
    Stop();
    stop_ = false;
    // A worker waits for the generation after the current one, even if it
    // starts only after the next job has been published.
    const uint64 current = generation_.load();
    for (int32 id = 1; id < n; id++)
      workers_.emplace_back([this, id, current]() { WorkerLoop(id, current); });
  }

  /// Runs job(part, parts) for part = 0 .. size()-1, part 0 here.
  void Run(int32 parts, const std::function<void(int32, int32)> &job) {
    LK_ASSERT(parts >= 1 && parts <= size());
    job_ = &job;
    parts_ = parts;
    pending_.store(size() - 1);
    error_ = nullptr;
    Publish();
    RunPart(0);
    // Spin while the others finish (their parts take as long as ours);
    // after ~100 us give the core away, in case a member was preempted
    // (more threads than cores, e.g. parallel jobs).
    for (uint32 spins = 0; pending_.load(std::memory_order_acquire) != 0;)
      if (++spins < 4096) LK_CPU_RELAX(); else std::this_thread::yield();
    job_ = nullptr;
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void Publish() {
    generation_.fetch_add(1);
    if (sleepers_.load() > 0) {
      std::lock_guard<std::mutex> lock(mu_);
      cv_.notify_all();
    }
  }

  void RunPart(int32 part) {
    if (part >= parts_) return;
    in_team_job = true;
    try {
      (*job_)(part, parts_);
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mu_);
      if (!error_) error_ = std::current_exception();
    }
    in_team_job = false;
  }

  void WorkerLoop(int32 id, uint64 seen) {
    for (;;) {
      auto start = std::chrono::steady_clock::now();
      uint32 spins = 0;
      while (generation_.load(std::memory_order_acquire) == seen) {
        LK_CPU_RELAX();
        if ((++spins & 255) != 0) continue;
        if (std::chrono::steady_clock::now() - start < kSpinTime) continue;
        std::unique_lock<std::mutex> lock(mu_);
        sleepers_.fetch_add(1);
        cv_.wait(lock, [&]() { return generation_.load() != seen; });
        sleepers_.fetch_sub(1);
      }
      seen = generation_.load();
      if (stop_) return;
      RunPart(id);
      pending_.fetch_sub(1, std::memory_order_release);
    }
  }

  void Stop() {
    if (workers_.empty()) return;
    stop_ = true;
    Publish();
    for (auto &w : workers_) w.join();
    workers_.clear();
  }

  std::vector<std::thread> workers_;
  std::atomic<uint64> generation_{0};
  std::atomic<int32> pending_{0};
  std::atomic<int32> sleepers_{0};
  std::atomic<bool> stop_{false};
  const std::function<void(int32, int32)> *job_ = nullptr;
  int32 parts_ = 1;
  std::mutex mu_, error_mu_;
  std::condition_variable cv_;
  std::exception_ptr error_;
};

Team &TheTeam() {
  static Team team;
  return team;
}

}  // namespace

void SetTeamSize(int32 n) {
  if (n < 1) LK_ERR << "Number of threads must be >= 1, got " << n;
  if (in_team_job) LK_ERR << "SetTeamSize called from inside a team job";
  TheTeam().Resize(n);
}

int32 TeamSize() { return TheTeam().size(); }

void TeamChunk(int64 n, int64 align, int32 part, int32 parts, int64 *begin,
               int64 *end) {
  LK_ASSERT(align >= 1 && parts >= 1 && part >= 0 && part < parts);
  const int64 units = (n + align - 1) / align, per = units / parts,
              extra = units % parts;
  const int64 first = part * per + std::min<int64>(part, extra);
  *begin = std::min(n, first * align);
  *end = std::min(n, (first + per + (part < extra ? 1 : 0)) * align);
}

void ParallelFor(int64 n, int64 align, int64 min_chunk,
                 const std::function<void(int64, int64)> &fn) {
  if (n <= 0) return;
  Team &team = TheTeam();
  int64 parts = team.size();
  if (min_chunk > 0) parts = std::min(parts, n / min_chunk);
  if (parts <= 1 || in_team_job) {
    fn(0, n);
    return;
  }
  team.Run(static_cast<int32>(parts), [&](int32 part, int32 num_parts) {
    int64 b, e;
    TeamChunk(n, align, part, num_parts, &b, &e);
    if (b < e) fn(b, e);
  });
}

}  // namespace lipkit

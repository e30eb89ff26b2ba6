#include "sim/step_team.hpp"

#include <omp.h>
#include <strings.h>

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <memory>

namespace jamflow::sim {
namespace {

using namespace std::chrono_literals;

thread_local StepTeam* led_team = nullptr;

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

/// CPUs the process may use: OpenMP's count (libgomp takes it from the process's mask at start
/// and, with places, keeps it), not the calling thread's mask, which is one CPU once
/// OMP_PROC_BIND or GOMP_CPU_AFFINITY has bound the thread: that made a bound team of two
/// sleep at every barrier (N = 20000, 2 threads bound to CPUs 0 and 1: 3.0e8 particle-steps/s
/// against 3.4e8 unbound, side by side; now 3.4e8 either way).
int available_cpus() { return std::max(1, omp_get_num_procs()); }

/// How long a wait spins before it sleeps. As libgomp: OMP_WAIT_POLICY=passive sleeps at
/// once (the local executor sets it when concurrent runs would put more threads than cores
/// on the machine), =active spins on. More threads than cores sleep at once too: a spinning
/// thread holds the core its partner needs (3 threads on 2 cores, N = 2401: 4.2e7
/// particle-steps/s spinning 10 µs, 7.6e7 sleeping at once, 4.7e7 with libgomp per step).
/// Otherwise 1 ms: longer than any step's gap between two bodies, so a worker sleeps only
/// when the leader does other work (checkpoints, summaries).
std::chrono::nanoseconds spin_budget(int size) {
  const char* policy = std::getenv("OMP_WAIT_POLICY");
  if (policy && strcasecmp(policy, "passive") == 0) return 0ns;
  if (size > available_cpus()) return 0ns;
  if (policy && strcasecmp(policy, "active") == 0) return 1h;
  return 1ms;
}

}  // namespace

void TeamMember::barrier() const {
  if (team_) team_->barrier();
}

int TeamMember::size() const { return team_ ? team_->size() : 1; }

StepTeam::StepTeam(int size) : size_(size), spin_(spin_budget(size)) {}

template <class Done>
void StepTeam::wait_for(const std::atomic<std::uint32_t>& word, Done done) {
  if (done(word.load(std::memory_order_acquire))) return;
  if (spin_.count() > 0) {
    const auto until = std::chrono::steady_clock::now() + spin_;
    for (unsigned k = 1;; ++k) {
      cpu_relax();
      if (done(word.load(std::memory_order_acquire))) return;
      if ((k & 63) == 0 && std::chrono::steady_clock::now() >= until) break;
    }
  }
  // Sleep. The count and the word are both seq_cst, so either publish() sees this sleeper
  // and wakes it, or this load sees the published value: no wake-up is lost.
  sleepers_.fetch_add(1, std::memory_order_seq_cst);
  for (std::uint32_t v = word.load(std::memory_order_seq_cst); !done(v); v = word.load(std::memory_order_seq_cst))
    word.wait(v, std::memory_order_seq_cst);
  sleepers_.fetch_sub(1, std::memory_order_relaxed);
}

void StepTeam::publish(std::atomic<std::uint32_t>& word, std::uint32_t value) {
  word.store(value, std::memory_order_seq_cst);
  if (sleepers_.load(std::memory_order_seq_cst) != 0) word.notify_all();
}

void StepTeam::barrier() {
  // Read before arriving: the phase cannot move on until this member has arrived.
  const std::uint32_t phase = phase_.load(std::memory_order_relaxed);
  if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == static_cast<std::uint32_t>(size_)) {
    arrived_.store(0, std::memory_order_relaxed);  // (before the phase: the next arrivals see it)
    publish(phase_, phase + 1);
  } else {
    wait_for(phase_, [phase](std::uint32_t p) { return p != phase; });
  }
}

void StepTeam::await_turn(int index) {
  wait_for(turn_, [index](std::uint32_t t) { return t == static_cast<std::uint32_t>(index); });
}

void StepTeam::pass_turn(int index) { publish(turn_, index + 1 == size_ ? 0 : static_cast<std::uint32_t>(index + 1)); }

void StepTeam::dispatch(Call call, void* body) {
  call_ = call;
  body_ = body;
  publish(generation_, generation_.load(std::memory_order_relaxed) + 1);
  TeamMember leader(this, 0);
  call(body, leader);
  barrier();  // every member done: the body's writes are the leader's to read
}

void StepTeam::serve(int index) {
  TeamMember me(this, index);
  // Counted from the team's start, not read: the leader may dispatch before this thread looks.
  for (std::uint32_t seen = 0;;) {
    wait_for(generation_, [seen](std::uint32_t g) { return g != seen; });
    ++seen;  // the leader dispatches again only after this body's closing barrier
    if (dismissed_) return;
    call_(body_, me);
    barrier();
  }
}

void StepTeam::dismiss() {
  dismissed_ = true;
  publish(generation_, generation_.load(std::memory_order_relaxed) + 1);
}

StepTeam* current_team() { return led_team; }

void with_team_impl(int threads, void (*work)(void*), void* context) {
  if (threads <= 1 || led_team != nullptr) {
    work(context);
    return;
  }
  // On the heap, not the stack: the leader's stack frames below it are written all the time.
  const auto owned = std::make_unique<StepTeam>(threads);
  StepTeam& team = *owned;
  std::exception_ptr error;
  auto work_caught = [&] {  // (nothing may leave an OpenMP region by an exception)
    try {
      work(context);
    } catch (...) {
      error = std::current_exception();
    }
  };
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const bool staffed = omp_get_num_threads() == threads;  // the same on every thread of the region
    if (t == 0 && staffed) {
      led_team = &team;
      work_caught();
      led_team = nullptr;
      team.dismiss();
    } else if (t == 0) {  // fewer threads than asked: the steps run solo (the same chunks)
      work_caught();
    } else if (staffed) {
      team.serve(t);
    }
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace jamflow::sim

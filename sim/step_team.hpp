#pragma once
// The threads of one run, kept together by one OpenMP parallel region for the whole run
// (with_team), synchronised by the engine's own spinning counters. Why not one region per
// step: libgomp's fork, barrier and join each make a futex system call (~1 µs on these VMs,
// README "Engine of d3d43fb"), three per step; a spinning counter costs one cache line
// between the cores (~0.45 µs a barrier, measured). The threads are OpenMP's (OMP_PROC_BIND,
// GOMP_CPU_AFFINITY, OMP_THREAD_LIMIT apply), and the waits honour OMP_WAIT_POLICY as
// libgomp's do: spin a while, then sleep (passive: sleep at once).

#include <atomic>
#include <chrono>
#include <cstdint>
#include <type_traits>

namespace jamflow::sim {

class StepTeam;

/// One thread's view of a team while it runs a body: its chunk(s) of the work and the team's
/// barrier. The work of a region comes in `chunks` numbered pieces (the run's `threads`); a
/// full team gives chunk t to member t, a solo team (one thread, when OpenMP gave fewer
/// threads than asked, or outside any team) does every chunk in order: the same chunks, so
/// the same bits, and a phase ends at a barrier either way.
class TeamMember {
 public:
  TeamMember() = default;  ///< a team of one
  TeamMember(StepTeam* team, int index) : team_(team), index_(index) {}

  /// f(c) for this member's chunks c of `chunks` (an `omp for schedule(static, 1) nowait`).
  template <class F>
  void each(int chunks, F&& f) const {
    if (!team_) {
      for (int c = 0; c < chunks; ++c) f(c);
    } else {
      f(index_);
    }
  }
  /// The same, members one after another in chunk order (an `ordered` loop).
  template <class F>
  void each_in_order(int chunks, F&& f) const;
  /// f() on the first member only, then a barrier (an `omp single`).
  template <class F>
  void single(F&& f) const {
    if (index_ == 0) f();
    barrier();
  }
  bool first() const { return index_ == 0; }
  void barrier() const;
  /// Threads of the team (1 for a solo member).
  int size() const;

 private:
  StepTeam* team_ = nullptr;
  int index_ = 0;
};

class StepTeam {
 public:
  explicit StepTeam(int size);
  StepTeam(const StepTeam&) = delete;
  StepTeam& operator=(const StepTeam&) = delete;

  int size() const { return size_; }
  /// Whether its waits spin before they sleep (the wait policy and CPU count, spin_budget).
  bool spins() const { return spin_.count() > 0; }

  /// body(TeamMember&) on every member (the calling thread, the leader, is member 0);
  /// returns when every member has finished. The body must not throw (as in an OpenMP region).
  template <class Body>
  void run(Body& body) {
    dispatch([](void* b, TeamMember& m) noexcept { (*static_cast<Body*>(b))(m); }, &body);
  }

  void barrier();
  /// Waits until the turn counter shows `index`, then the caller runs; pass_turn() hands on.
  void await_turn(int index);
  void pass_turn(int index);

  /// Workers: runs the leader's bodies until dismissed (with_team's region).
  void serve(int index);
  /// Leader: ends the workers' serve().
  void dismiss();

 private:
  using Call = void (*)(void*, TeamMember&) noexcept;
  void dispatch(Call call, void* body);
  /// Returns once done(word) holds: spins for the wait policy's budget, then sleeps.
  template <class Done>
  void wait_for(const std::atomic<std::uint32_t>& word, Done done);
  /// Stores `value` and wakes the sleepers, if any (no system call when none sleeps).
  void publish(std::atomic<std::uint32_t>& word, std::uint32_t value);

  // Each group in a 128-byte block of its own: the members write them from different cores,
  // and the L2 prefetcher fetches lines in aligned pairs, so 64 bytes apart still share.
  alignas(128) int size_;  // (read only once the team runs)
  std::chrono::nanoseconds spin_;
  alignas(128) std::atomic<std::uint32_t> generation_{0};  ///< bumped per dispatched body
  // Beside the counter the workers spin on: one transfer brings them the body with it.
  Call call_ = nullptr;
  void* body_ = nullptr;
  bool dismissed_ = false;
  alignas(128) std::atomic<std::uint32_t> arrived_{0};
  alignas(128) std::atomic<std::uint32_t> phase_{0};  ///< bumped per completed barrier
  alignas(128) std::atomic<std::uint32_t> turn_{0};
  alignas(128) std::atomic<std::uint32_t> sleepers_{0};  // (the class's 128-byte alignment pads its block)
};

template <class F>
void TeamMember::each_in_order(int chunks, F&& f) const {
  if (!team_) {
    for (int c = 0; c < chunks; ++c) f(c);
    return;
  }
  team_->await_turn(index_);
  f(index_);
  team_->pass_turn(index_);
}

/// The team the calling thread leads inside with_team, or nullptr.
StepTeam* current_team();

/// Runs work() on the calling thread while threads − 1 OpenMP threads serve current_team()
/// (nothing more than work() for threads ≤ 1, inside another team, or when OpenMP gives one
/// thread). Exceptions from work() pass through once the team has been dismissed.
void with_team_impl(int threads, void (*work)(void*), void* context);
template <class Work>
void with_team(int threads, Work&& work) {
  with_team_impl(threads, [](void* w) { (*static_cast<std::remove_reference_t<Work>*>(w))(); }, &work);
}

/// body(TeamMember&) by a team of `threads` chunks: the current team if it has that size (a
/// step inside a run), else a team opened for this call alone (a step called on its own, as
/// the tests do), else a solo member doing every chunk.
template <class Body>
void run_in_team(int threads, Body&& body) {
  auto on_current = [&] {
    if (StepTeam* team = current_team(); team && team->size() == threads) {
      team->run(body);
    } else {
      TeamMember solo;
      body(solo);
    }
  };
  if (StepTeam* team = current_team(); team && team->size() == threads)
    on_current();
  else
    with_team(threads, on_current);
}

}  // namespace jamflow::sim

#pragma once
// Which particles each thread of a run owns (owner computes, pair_forces.hpp), and how that
// split follows the threads' measured speed. No bit of a run depends on the split: each
// particle's force is summed in the serial order by whichever thread owns it, and the virial is
// summed per 64-particle segment (virial_segment), segments folded in order, whoever owned them;
// so the split is free to follow the cores. That matters on shared machines: on this VM one
// vCPU ran the engine 27 % slower than the other for hours (taskset one-thread runs at N = 20000:
// 1.49e8 on CPU 0, 2.05e8 on CPU 1), and equal stripes made the fast thread wait for the slow one
// (thread 0's stripe cut to 42 % by hand: 2.13e8 → 2.54e8 on the two threads). SplitBalancer
// moves the split at list builds, and keeps a move only if the team's steps got shorter.

#include <cstdint>
#include <vector>

namespace jamflow::sim {

/// Particles per virial segment, and the grain of every thread split: a segment is one thread's.
inline constexpr int virial_segment_shift = 6;
inline constexpr int virial_segment = 1 << virial_segment_shift;
/// Segments of N particles (the last may be partial).
inline std::size_t virial_segments(int n) { return (static_cast<std::size_t>(n) + virial_segment - 1) >> virial_segment_shift; }

/// Thread t of `threads` owns [split[t], split[t + 1]): about N/T each, cut on segment
/// boundaries (a thread may own none when N < 64 T).
std::vector<std::int32_t> equal_split(int n, int threads);

/// The split moved halfway towards equal time per thread, given each thread's measured work
/// busy[t] (any clock) on its current particles: particles per unit time is each thread's speed,
/// and each gets N × its share of the summed speed. Halfway, so that one noisy measurement
/// does not swing it; on segment boundaries; unchanged when some thread with particles has no
/// time measured. A thread with none gets the mean speed of the others (it gets work back).
std::vector<std::int32_t> balanced_split(const std::vector<std::int32_t>& split, const std::vector<double>& busy);

/// The last 128 of a series of per-step tick counts, and their median.
class StepTimes {
 public:
  static constexpr int kept = 128;
  void add(std::uint64_t ticks) {
    ticks_[count_ % kept] = ticks;
    ++count_;
  }
  long long count() const { return count_; }  ///< added since the last clear()
  void clear() { count_ = 0; }
  /// The median of the last min(count, 128) (0 if none).
  double median() const;

 private:
  std::uint64_t ticks_[kept] = {};
  long long count_ = 0;
};

/// Decides, at list builds, where a threaded run's split goes: balanced_split's proposal from
/// the threads' median work per step, tried for one build interval and kept only if the team's
/// median step (the leader's wall time of the step bodies) got shorter by 1 %; otherwise the
/// split goes back and proposals pause for 1, 2, 4 … 16 builds. Equal work is not always equal
/// time: on this VM the second thread of a team starts each phase ~1 µs late (the lines the
/// leader just wrote) — at N = 2401 its work measured 50 % above the leader's for equal halves,
/// and the split that equalised the work was 1–4 % slower. The trial keeps what the clock says.
class SplitBalancer {
 public:
  /// Balanced only from this many particles per thread: below, a thread's step is a few µs
  /// and mostly fixed costs (lines from the other core) that no split removes. At N = 2401
  /// on two threads moving 128 particles changed the second thread's work by ~3 %, and the
  /// trials, each a coin toss in ±5 % of noise between build intervals, drifted the split to
  /// 1792/609: mono 2.69e8 equal → 2.54e8–2.60e8.
  static constexpr int min_particles_per_thread = 4096;
  static bool applies(int n, int threads) { return n >= min_particles_per_thread * threads; }
  /// The leader's wall ticks for one step's body.
  void step_taken(std::uint64_t ticks) { wall_.add(ticks); }
  /// At a build, from at least `min_steps` steps since the last turn: may change `split`, and
  /// returns true (the caller's per-thread timings start again too); false when too few.
  /// `busy` is each thread's median work per step on the current split.
  bool at_build(std::vector<std::int32_t>& split, const std::vector<double>& busy);
  static constexpr int min_steps = 16;

 private:
  StepTimes wall_;
  bool trying_ = false;
  std::vector<std::int32_t> before_;  ///< the split the trial left
  double before_step_ = 0;            ///< its median step
  int pause_ = 0, next_pause_ = 1;
};

/// A cheap monotonic tick count for timing a thread's own work (the TSC on x86-64; this
/// machine class has a constant, synchronised one): only differences on one thread are used.
std::uint64_t work_ticks();

}  // namespace jamflow::sim

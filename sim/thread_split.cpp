#include "sim/thread_split.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace jamflow::sim {
namespace {

/// Cut points (t = 1 … T − 1) on segment boundaries, in segment units b_t of S = ⌈N/64⌉: each a
/// segment after the one before while there are segments for all, the ends 0 and N.
std::vector<std::int32_t> on_segments(const std::vector<double>& cut, int n) {
  const int threads = static_cast<int>(cut.size()) - 1;
  const long long segments = static_cast<long long>(virial_segments(n));
  const bool each_one = segments >= threads;
  std::vector<long long> b(cut.size(), 0);
  b.back() = segments;
  for (int t = 1; t < threads; ++t) {
    const long long lo = b[t - 1] + (each_one ? 1 : 0), hi = each_one ? segments - (threads - t) : segments;
    b[t] = std::clamp(std::llround(cut[t] / virial_segment), lo, hi);
  }
  std::vector<std::int32_t> split(cut.size());
  for (std::size_t t = 0; t < b.size(); ++t) split[t] = static_cast<std::int32_t>(std::min<long long>(b[t] * virial_segment, n));
  return split;
}

}  // namespace

std::vector<std::int32_t> equal_split(int n, int threads) {
  std::vector<double> cut(static_cast<std::size_t>(threads) + 1);
  for (int t = 0; t <= threads; ++t) cut[t] = static_cast<double>(n) * t / threads;
  return on_segments(cut, n);
}

std::vector<std::int32_t> balanced_split(const std::vector<std::int32_t>& split, const std::vector<double>& busy) {
  const int threads = static_cast<int>(split.size()) - 1;
  const int n = split.back();
  if (threads < 2 || busy.size() != static_cast<std::size_t>(threads)) return split;
  std::vector<double> speed(threads, 0.0);
  double known = 0;
  int timed = 0;
  for (int t = 0; t < threads; ++t) {
    const double count = split[t + 1] - split[t];
    if (count == 0) continue;
    if (!(busy[t] > 0)) return split;  // a thread with work and no time: nothing to go by
    speed[t] = count / busy[t];
    known += speed[t];
    ++timed;
  }
  if (timed == 0) return split;
  for (int t = 0; t < threads; ++t)
    if (split[t + 1] == split[t]) speed[t] = known / timed;
  double total = 0;
  for (const double v : speed) total += v;
  std::vector<double> cut(static_cast<std::size_t>(threads) + 1, 0.0);
  double before = 0;
  for (int t = 0; t < threads; ++t) {
    before += n * speed[t] / total;
    cut[t + 1] = 0.5 * (split[t + 1] + before);  // halfway from the current cut
  }
  return on_segments(cut, n);
}

double StepTimes::median() const {
  const long long n = std::min<long long>(count_, kept);
  if (n == 0) return 0;
  std::uint64_t v[kept];
  std::copy(ticks_, ticks_ + n, v);
  std::nth_element(v, v + n / 2, v + n);
  return static_cast<double>(v[n / 2]);
}

bool SplitBalancer::at_build(std::vector<std::int32_t>& split, const std::vector<double>& busy) {
  if (wall_.count() < min_steps) return false;
  const double step = wall_.median();
  wall_.clear();
  if (trying_ && before_.size() != split.size()) trying_ = false;  // (the split was reset meanwhile)
  if (trying_) {
    trying_ = false;
    if (step < 0.99 * before_step_) {
      next_pause_ = 1;  // better: go on from here
    } else {
      split = before_;  // not better: back, and wait longer before the next try
      pause_ = next_pause_;
      next_pause_ = std::min(2 * next_pause_, 16);
      return true;
    }
  }
  if (pause_ > 0) {
    --pause_;
    return true;
  }
  std::vector<std::int32_t> proposal = balanced_split(split, busy);
  if (proposal == split) return true;
  before_ = split;
  before_step_ = step;
  split = std::move(proposal);
  trying_ = true;
  return true;
}

std::uint64_t work_ticks() {
#if defined(__x86_64__) || defined(__i386__)
  return __builtin_ia32_rdtsc();
#else
  return static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
#endif
}

}  // namespace jamflow::sim

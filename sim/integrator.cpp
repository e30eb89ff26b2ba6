#include "sim/integrator.hpp"

#include <algorithm>
#include <utility>
#include <vector>

#include "sim/avx_clones.hpp"
#include "sim/failure_check.hpp"
#include "sim/lees_edwards_box.hpp"
#include "sim/neighbour_list.hpp"
#include "sim/step_team.hpp"
#include "sim/thread_split.hpp"

namespace jamflow::sim {
namespace {

/// Particle k's drift after its kick: the kicked velocity stored, the used forces zeroed, the
/// non-affine displacement (the peculiar velocity v − γ̇ y e_x integrated since the build) and
/// the position advanced; returns |u|². Every value is read once and kept in a local (y is
/// the position before the drift): GCC does not carry the restrict of the arrays across the
/// stores in between, and reloaded vx, vy, ux, uy after storing them (a store-to-load wait per
/// vector, 23 % of bi N = 2401's time). Always inlined into kick_drift's vectorised loops.
[[gnu::always_inline]] inline double drift_one(int k, double vxk, double vyk, double y, double g, double dt,
                                               double* __restrict vx, double* __restrict vy, double* __restrict fx,
                                               double* __restrict fy, double* __restrict ux, double* __restrict uy,
                                               double* __restrict xy) {
  vx[k] = vxk;
  vy[k] = vyk;
  fx[k] = 0;
  fy[k] = 0;
  const double uxk = ux[k] + (vxk - g * y) * dt, uyk = uy[k] + vyk * dt;
  ux[k] = uxk;
  uy[k] = uyk;
  xy[2 * k] += vxk * dt;
  xy[2 * k + 1] = y + vyk * dt;
  return uxk * uxk + uyk * uyk;
}

/// Half kick and drift of particles [begin, end), after the last step's pending half kick
/// with h_prev when h_prev != 0 (two adds, as two separate kicks do: the same bits). Returns
/// the largest squared non-affine displacement since the build. Also zeroes the forces just
/// used (the pair loop adds into them: no separate memset pass). Vectorised: __restrict plus an explicit simd max reduction;
/// an AVX clone where the CPU has it (no FMA: the same IEEE operations, so the same bits on
/// every machine).
JAMFLOW_AVX_CLONE double kick_drift(State& s, double h_prev, double dt, int begin, int end) {
  const double h = 0.5 * dt, g = s.gamma_dot;
  double* __restrict vx = s.vx.data();
  double* __restrict vy = s.vy.data();
  double* __restrict fx = s.fx.data();
  double* __restrict fy = s.fy.data();
  double* __restrict ux = s.ux.data();
  double* __restrict uy = s.uy.data();
  double* __restrict xy = s.xy.data();
  double drift2 = 0;
  // Two copies of the loop (the pending kick's branch outside): one pass over the arrays either way.
  if (h_prev != 0) {
#pragma omp simd reduction(max : drift2)
    for (int k = begin; k < end; ++k) {
      const double fxk = fx[k], fyk = fy[k];
      double vxk = vx[k] + h_prev * fxk, vyk = vy[k] + h_prev * fyk;
      vxk += h * fxk;
      vyk += h * fyk;
      drift2 = std::max(drift2, drift_one(k, vxk, vyk, xy[2 * k + 1], g, dt, vx, vy, fx, fy, ux, uy, xy));
    }
    return drift2;
  }
#pragma omp simd reduction(max : drift2)
  for (int k = begin; k < end; ++k) {
    const double fxk = fx[k], fyk = fy[k];
    const double vxk = vx[k] + h * fxk, vyk = vy[k] + h * fyk;
    drift2 = std::max(drift2, drift_one(k, vxk, vyk, xy[2 * k + 1], g, dt, vx, vy, fx, fy, ux, uy, xy));
  }
  return drift2;
}

/// Second half kick (h = Δt/2) of particles [begin, end).
JAMFLOW_AVX_CLONE void end_kick(State& s, double h, int begin, int end) {
  double* __restrict vx = s.vx.data();
  double* __restrict vy = s.vy.data();
  const double* __restrict fx = s.fx.data();
  const double* __restrict fy = s.fy.data();
#pragma omp simd
  for (int k = begin; k < end; ++k) {
    vx[k] += h * fx[k];
    vy[k] += h * fy[k];
  }
}

/// The box update that follows a step's drift (offset, strain and drift maximum since the
/// build, rebuild test), computed without changing the state: every thread of the team takes
/// it from the same data, so no thread waits for one to decide; commit() writes it back.
struct BoxStep {
  double offset, strain, max_drift2;
  long long wraps;
  bool rebuild;
};

BoxStep box_step(const State& s, double dt, double drift2) {
  // No wrapping here: between builds the list's image codes carry the boundary crossings.
  BoxStep b{0, s.list.strain_since_build + s.gamma_dot * dt, std::max(s.list.max_drift2, drift2),
            s.list.offset_wraps, false};
  b.offset = advance_offset(s.offset, s.gamma_dot, s.L, dt, &b.wraps);
  b.rebuild = needs_rebuild(b.max_drift2, b.strain, s.list.sigma_max, s.list.skin);
  return b;
}

void commit(State& s, const BoxStep& b) {
  s.offset = b.offset;
  s.list.offset_wraps = b.wraps;
  s.list.strain_since_build = b.strain;
  s.list.max_drift2 = b.max_drift2;
}

/// The pending half kick's h for the next kick_drift (0: none), consumed.
double take_pending(State& s) {
  if (!s.kick_pending) return 0;
  s.kick_pending = false;
  return s.pending_half_dt;
}

/// What thread t hands the others in a threaded step, in a 128-byte block of its own: two
/// threads writing one line (or the line of a vector allocated per step, beside malloc's
/// bookkeeping) pass it between the cores, ~0.2 µs a time when they sit on different L3s.
struct alignas(128) ThreadSlot {
  double drift2 = 0;
  PairSums part;
  std::uint64_t carry = 0;
  /// Ticks of work (kicks, drift, pairs; no waits) of the step under way, and of the steps since
  /// the split was last balanced.
  std::uint64_t busy = 0;
  StepTimes steps;
  /// At the start of a step: the last one's work into the series.
  void close_step() {
    if (busy == 0) return;
    steps.add(busy);
    busy = 0;
  }
};

/// The calling thread's slots and balancer, kept from step to step (anew for another count).
struct KeptTeam {
  std::vector<ThreadSlot> slot;
  /// The leader's alone, written every step: a 128-byte block apart from what all members read.
  alignas(128) SplitBalancer balancer;
};
KeptTeam& kept_team(int threads) {
  static thread_local KeptTeam kept;
  if (kept.slot.size() != static_cast<std::size_t>(threads)) kept = KeptTeam{std::vector<ThreadSlot>(threads), {}};
  return kept;
}

/// Whether a threaded run's split follows its threads (timed, balanced at builds).
bool balancing(const State& s, int threads) {
  return s.balance_threads && SplitBalancer::applies(s.N, threads);
}

/// At a list build of a threaded run: SplitBalancer's turn, given each thread's median step of
/// work over at least 16 steps, which then start again. The median, not the sum: a thread
/// descheduled for another process (a time slice, ~1 ms against a ~60 µs step) shows it on a
/// few steps only, and that stall does not shrink with its share of the particles — a slower
/// core shows on every step (27 % at N = 20000 on this VM's CPU 0 for hours). Called by one
/// member while the others wait, so it may read and reset every slot.
void rebalance(State& s, KeptTeam& team) {
  if (!balancing(s, static_cast<int>(team.slot.size())) || s.list.split.size() != team.slot.size() + 1) return;
  for (const ThreadSlot& t : team.slot)
    if (t.steps.count() < SplitBalancer::min_steps) return;
  std::vector<double> busy(team.slot.size());
  for (std::size_t t = 0; t < team.slot.size(); ++t) busy[t] = team.slot[t].steps.median();
  if (team.balancer.at_build(s.list.split, busy))
    for (ThreadSlot& t : team.slot) t.steps.clear();
}

void leave_pending(State& s, double dt) {
  s.kick_pending = true;
  s.pending_half_dt = 0.5 * dt;
}

PairSums serial_step(State& s, const SpringDashpot& law, double dt, bool virial, bool track, StepEnd end,
                     EndChecks* checks) {
  const int n = s.N;
  const BoxStep b = box_step(s, dt, kick_drift(s, take_pending(s), dt, 0, n));
  commit(s, b);
  if (b.rebuild) build_neighbour_list(s);
  if (track) s.list.begin_tracked_evaluation();
  const PairSums sums = pair_forces_all(s, pair_step(s, law.zeta, virial, track));
  if (end == StepEnd::kick_pending) {
    leave_pending(s, dt);
  } else {
    end_kick(s, 0.5 * dt, 0, n);
    if (checks) {
      checks->non_finite = non_finite_carry(s, 0, n) != 0;
      if (checks->kinetics) add_peculiar_sums(s, 0, n, checks->peculiar);
    }
  }
  return sums;
}

}  // namespace

PairSums velocity_verlet_step(State& s, const SpringDashpot& law, double dt, bool virial, bool track, StepEnd end,
                              EndChecks* checks) {
  const int n = s.N, threads = std::max(1, s.threads);
  if (end == StepEnd::kick_pending) checks = nullptr;  // (documented: checks need the end velocities)
  if (checks) checks->peculiar = {}, checks->non_finite = false;
  if (threads == 1) return serial_step(s, law, dt, virial, track, end, checks);
  // One team body per step (step_team.hpp: the run's threads, kept from step to step).
  // Owner computes: thread t kicks, drifts and sums the forces of its own particles
  // list.split[t] … list.split[t+1] only (pair_forces_owned), each particle's force in the
  // serial loop's order, so the trajectory is that of one thread, bit for bit, and the virial
  // goes by 64-particle segments folded in order: the one-thread sums too. No thread writes
  // another's particles' forces, so there are no force buffers to add. The list built by the
  // team is the serial one. No bit depends on the split, so builds move it to where the
  // threads' measured times are equal (rebalance, thread_split.hpp).
  if (!thread_pairs_current(s, threads)) assign_thread_pairs(s, threads);  // a list built outside a step
  const double h_prev = take_pending(s);
  KeptTeam& kept = kept_team(threads);
  std::vector<ThreadSlot>& slot = kept.slot;
  bool committed = false;
  BoxStep taken{};
  BuildScratch& scratch = kept_build_scratch();  // the caller's, shared by the team when the list is rebuilt
  double* const segment_virial = virial ? kept_segment_virial(n) : nullptr;
  // Each thread times its own work (not its waits) for rebalance(); the split is read anew in
  // each phase, as a build may move it.
  const bool timing = balancing(s, threads);
  auto timed = [&s, &slot, timing](int t, auto&& work) {
    const std::pair<int, int> mine = thread_particles(s, t);
    if (!timing) return work(mine);
    const std::uint64_t start = work_ticks();
    work(mine);
    slot[t].busy += work_ticks() - start;
  };
  const std::uint64_t body_start = work_ticks();
  // The scalars by value: the other members read them from the closure's few lines, not from
  // wherever the leader's frame keeps each (every line the leader wrote this step is a transfer).
  run_in_team(threads, [&, h_prev, dt, n, threads, virial, track, end, checks, segment_virial,
                        timed](const TeamMember& team) {
    team.each(threads, [&](int t) {
      slot[t].close_step();
      timed(t, [&](std::pair<int, int> mine) { slot[t].drift2 = kick_drift(s, h_prev, dt, mine.first, mine.second); });
    });
    // A plain step has one barrier, after the drift (the pairs read every thread's
    // positions), and the body's end (two on steps that end with their velocities). Every
    // thread takes the box update itself; only a rebuild, or the contact stamps' wrap, changes
    // the shared state inside the body, behind a barrier of its own.
    team.barrier();
    double drift2 = 0;
    for (const ThreadSlot& t : slot) drift2 = std::max(drift2, t.drift2);
    const BoxStep b = box_step(s, dt, drift2);
    const bool change = b.rebuild || (track && s.list.contact_stamp == 255);
    if (team.first()) taken = b;  // read after the body: every thread's b is the same
    if (change) {  // the same branch on every thread: b and the stamp come from the same data
      team.barrier();
      team.single([&] {
        commit(s, b);
        committed = true;
        if (!b.rebuild && track) s.list.begin_tracked_evaluation();
      });
      if (b.rebuild) {
        build_neighbour_list_in_team(s, scratch, team, threads);
        team.single([&] {
          rebalance(s, kept);
          assign_thread_pairs(s, threads);
          if (track) s.list.begin_tracked_evaluation();
        });
      }
    }
    // Without a change the state still holds the old box: the pairs see b's, and the next stamp.
    PairStep ps = change ? pair_step(s, law.zeta, virial, track)
                         : pair_step(s, b.offset, b.wraps,
                                     static_cast<std::uint8_t>(s.list.contact_stamp + (track ? 1 : 0)), law.zeta,
                                     virial, track);
    ps.segment_virial = segment_virial;
    team.each(threads, [&](int t) { timed(t, [&](auto) { slot[t].part = pair_forces_owned(s, ps, t); }); });
    if (end == StepEnd::kick_pending) return;
    team.barrier();  // other threads' pairs read these velocities for their dashpots
    if (!checks) {
      team.each(threads, [&](int t) {
        timed(t, [&](std::pair<int, int> mine) { end_kick(s, 0.5 * dt, mine.first, mine.second); });
      });
      return;
    }
    // Each thread checks the particles it just kicked; the peculiar sums handed from thread
    // to thread in order (one accumulator: the bits of one loop, as the sampler's).
    team.each(threads, [&](int t) {
      timed(t, [&](std::pair<int, int> mine) {
        end_kick(s, 0.5 * dt, mine.first, mine.second);
        slot[t].carry = non_finite_carry(s, mine.first, mine.second);
      });
    });
    if (checks->kinetics)
      team.each_in_order(threads, [&](int t) {
        timed(t, [&](std::pair<int, int> mine) { add_peculiar_sums(s, mine.first, mine.second, checks->peculiar); });
      });
  });
  if (timing) kept.balancer.step_taken(work_ticks() - body_start);
  if (checks)
    for (const ThreadSlot& t : slot) checks->non_finite = checks->non_finite || t.carry != 0;
  if (!committed) {  // the box update every thread took, written back once all have read the old one
    commit(s, taken);
    if (track) s.list.begin_tracked_evaluation();  // the stamp was below 255: just the next one
  }
  if (end == StepEnd::kick_pending) leave_pending(s, dt);
  return summed_in_thread_order(slot, [](const ThreadSlot& t) -> const PairSums& { return t.part; }, segment_virial, n);
}

void complete_kick(State& s) {
  if (!s.kick_pending) return;
  s.kick_pending = false;
  end_kick(s, s.pending_half_dt, 0, s.N);
}

PairSums initial_forces(State& s, const SpringDashpot& law, bool track) {
  if (s.list.size() == 0 && s.list.builds == 0) build_neighbour_list(s);
  return compute_pair_forces(s, law, false, track);
}

}  // namespace jamflow::sim

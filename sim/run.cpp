// One run: preparation (or checkpoint / continuation start), the sheared transient, sampling
// with the optional adaptive stop, periodic checkpoints, and the summary of DESIGN.md §6.

#include <chrono>
#include <cmath>
#include <ctime>

#include "sim/checkpoint.hpp"
#include "sim/failure_check.hpp"
#include "sim/integrator.hpp"
#include "sim/overlap_removal.hpp"
#include "sim/preparation.hpp"
#include "sim/result_file.hpp"
#include "sim/run_internal.hpp"
#include "sim/step_team.hpp"

namespace jamflow::sim {
namespace {

using Clock = std::chrono::steady_clock;

long long steps_for(double strain, double per_step) {
  // Integer step targets: the protocol never depends on a floating-point strain sum.
  return static_cast<long long>(std::ceil(strain / per_step - 1e-9));
}

const char* stage_name(Stage s) { return s == Stage::equilibrate ? "equilibrate" : "sample"; }

/// CPU seconds as a run's cost is counted: the calling thread's alone when the run has one thread
/// (so runs sharing a process, as the study's, each get their own), the whole process's when it
/// has a team (jamflow sim and the workers run one run per process).
double run_cpu_seconds(int threads) {
  timespec t{};
  clock_gettime(threads > 1 ? CLOCK_PROCESS_CPUTIME_ID : CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

RunOutcome run_in_this_team(const Parameters& p, const RunOptions& o, WorkCounters* work_out, long long stop_at_step);

}  // namespace

RunOutcome run(const Parameters& p, const RunOptions& options) { return run_counted(p, options, nullptr); }

RunOutcome run_counted(const Parameters& p, const RunOptions& o, WorkCounters* work_out, long long stop_at_step) {
  // The run's threads stay one team from preparation to summary (step_team.hpp).
  RunOutcome outcome;
  with_team(p.threads, [&] { outcome = run_in_this_team(p, o, work_out, stop_at_step); });
  return outcome;
}

namespace {

RunOutcome run_in_this_team(const Parameters& p, const RunOptions& o, WorkCounters* work_out, long long stop_at_step) {
  const auto t_start = Clock::now();
  const double cpu_start = run_cpu_seconds(p.threads);
  const Derived d = derive(p);
  const nlohmann::json pj = parameters_to_json(p);
  const MeasureFlags flags = MeasureFlags::from(p.measure);
  const SpringDashpot law{d.zeta};
  const double per_step = d.gamma_dot * p.dt, V = d.L * d.L;

  Checkpoint c{State{}, Sampler(flags), RunClock{}};
  bool restored = false;
  if (!o.files.checkpoint.empty()) {
    if (auto ck = load_checkpoint(o.files.checkpoint, o.files.checkpoint_prev, pj, flags)) {
      c = std::move(*ck);
      restored = true;
    }
  }
  if (!restored) {
    if (o.stop_signal && o.stop_signal->load()) return {RunStatus::interrupted, {}};
    if (!o.files.initial_state.empty()) {
      c.state = continue_from(p, d, o.files.initial_state);
    } else {
      const double T0 = p.initial_temperature.value_or(auto_initial_temperature(p, d));
      OverlapRemoval removal;
      c.state = prepare_state(p, d, T0, c.clock.prep_steps, &removal);
      c.clock.overlap_removal_steps = removal.iterations;
      c.clock.overlap_energy_per_particle = removal.energy_per_particle;
    }
    initial_forces(c.state, law, flags.collisions);
  }
  State& s = c.state;
  s.threads = p.threads;
  Sampler& sampler = c.sampler;
  RunClock& clock = c.clock;

  const long long equil_steps = steps_for(p.strain_equil, per_step);
  const long long sample_min = steps_for(p.strain_sample, per_step);
  const long long sample_max = p.target_rel_error > 0 ? std::max(sample_min, steps_for(p.strain_max, per_step)) : sample_min;
  // The adaptive stop looks at the errors every half unit of strain (a whole number of samples).
  const long long adapt_every = std::max<long long>(1, steps_for(0.5, per_step) / p.sample_every) * p.sample_every;
  const double sample_interval = p.sample_every * p.dt;

  long long session_steps = restored ? 0 : clock.prep_steps;
  auto last_progress = t_start, last_checkpoint = t_start;
  struct Totals {
    double wall, cpu;
    long long steps;
  };
  auto totals = [&]() {
    const double wall = clock.wall_before + std::chrono::duration<double>(Clock::now() - t_start).count();
    return Totals{wall, clock.cpu_before + run_cpu_seconds(p.threads) - cpu_start, clock.steps_before + session_steps};
  };
  auto checkpoint_now = [&]() {
    if (o.files.checkpoint.empty()) return;
    complete_kick(c.state);
    const auto [wall, cpu, steps] = totals();
    RunClock saved = clock;
    saved.wall_before = wall;
    saved.cpu_before = cpu;
    saved.steps_before = steps;
    std::swap(clock, saved);
    save_checkpoint(o.files.checkpoint, o.files.checkpoint_prev, pj, c);
    std::swap(clock, saved);
  };
  auto summary_base = [&](const char* status) {
    const auto [wall, cpu, steps] = totals();
    nlohmann::json j = {{"parameters", pj},
                        {"engine_version", engine_version()},
                        {"zeta", d.zeta},
                        {"t_c", d.t_c},
                        {"gamma_dot", d.gamma_dot},
                        {"L", d.L},
                        {"steps", clock.sheared_steps},
                        {"strain", clock.sheared_steps * per_step},
                        {"strain_sampled", clock.sample_steps * per_step},
                        {"wall_s", wall},
                        {"cpu_s", cpu},
                        {"particle_steps_per_s", wall > 0 ? static_cast<double>(steps) * p.N / wall : 0.0},
                        {"status", status}};
    if (clock.overlap_removal_steps >= 0) {
      const OverlapRemoval removal{clock.overlap_removal_steps, clock.overlap_energy_per_particle};
      j["preparation"] = {{"overlap_removal_steps", removal.iterations},
                          {"elastic_energy_per_particle", removal.energy_per_particle},
                          {"overlaps_removed", removal.converged()}};
    }
    return j;
  };

  std::optional<Failure> failure;
  while (clock.stage != Stage::done) {
    if (clock.stage == Stage::equilibrate && clock.sheared_steps >= equil_steps) {
      clock.stage = Stage::sample;
      clock.sample_steps = 0;
      sampler.new_contacts = 0;
    }
    if ((o.stop_signal && o.stop_signal->load()) || clock.sheared_steps == stop_at_step) {
      checkpoint_now();
      if (work_out) *work_out = sampler.work;
      return {RunStatus::interrupted, {}};
    }
    const bool sampling = clock.stage == Stage::sample;
    const bool sample_now = sampling && (clock.sample_steps + 1) % p.sample_every == 0;
    const bool virial = sample_now && sampler.needs_virial();
    const bool track = sampler.needs_tracking();
    // Nothing reads the velocities after a step that neither samples nor checks for non-finite
    // values: its second half kick goes into the next step's first pass (same bits, one pass
    // over memory fewer); checkpoints and the end of the loop complete it.
    const bool plain = !sample_now && (clock.sheared_steps + 1) % 1000 != 0;
    // The other steps check for non-finite values (and sampling ones take the kinetic sums)
    // inside the step, on the threads that kicked the particles.
    EndChecks checks;
    checks.kinetics = sample_now && sampler.needs_kinetics();
    const PairSums sums = velocity_verlet_step(s, law, p.dt, virial, track,
                                               plain ? StepEnd::kick_pending : StepEnd::velocities, &checks);
    ++session_steps;
    ++clock.sheared_steps;
    if (virial) ++sampler.work.virial_evaluations;
    if (track) ++sampler.work.tracked_steps;
    if (sampling) sampler.new_contacts += sums.new_contacts;

    if (sums.worst_overlap > max_overlap_ratio) {
      failure = Failure{clock.sheared_steps, s.id[sums.worst_particle], "overlap", sums.worst_overlap};
      break;
    }
    if (checks.non_finite) {
      failure = first_non_finite(s, clock.sheared_steps);
      if (failure) break;
    }
    if (sampling) {
      ++clock.sample_steps;
      if (sample_now) {
        sampler.sample(s, sums, sample_interval, checks.kinetics ? &checks.peculiar : nullptr);
        if (sampler.needs_kinetics() && sampler.T.pending_n == 0 && !sampler.T.values.empty() &&
            sampler.T.values.back() > max_temperature) {
          failure = Failure{clock.sheared_steps, -1, "temperature", sampler.T.values.back()};
          break;
        }
        const auto k = static_cast<long long>(sampler.snapshots.size());
        if (flags.snapshots && k < 4 && clock.sample_steps * 3 >= k * sample_min)
          sampler.take_snapshot(s, clock.sheared_steps * per_step);
      }
      if (clock.sample_steps >= sample_min) {
        if (p.target_rel_error == 0 || clock.sample_steps >= sample_max)
          clock.stage = Stage::done;
        else if (clock.sample_steps % adapt_every == 0 && sampler.worst_relative_error(p, d, V) <= p.target_rel_error)
          clock.stage = Stage::done;
      }
    }
    if ((session_steps & 63) == 0) {
      const auto now = Clock::now();
      if (o.on_progress && now - last_progress >= std::chrono::seconds(1)) {
        last_progress = now;
        const Totals t = totals();
        o.on_progress({stage_name(clock.stage), clock.sheared_steps, clock.sheared_steps * per_step,
                       (equil_steps + sample_min) * per_step, t.wall > 0 ? t.steps * p.N / t.wall : 0.0});
      }
      if (std::chrono::duration<double>(now - last_checkpoint).count() >= o.checkpoint_interval_s) {
        checkpoint_now();
        last_checkpoint = Clock::now();
      }
    }
  }

  complete_kick(s);  // the final state (and a failure's) with the step's end velocities
  if (work_out) *work_out = sampler.work;
  if (failure) {
    nlohmann::json summary = summary_base("failed");
    summary["failure"] = failure->to_json();
    if (!o.files.result.empty()) write_result(o.files.result, pj, summary, s, sampler, sample_interval);
    return {RunStatus::failed, summary};
  }
  if (flags.snapshots && (sampler.snapshots.empty() || sampler.snapshots.back().strain != clock.sheared_steps * per_step))
    sampler.take_snapshot(s, clock.sheared_steps * per_step);
  nlohmann::json summary = summary_base("done");
  summary.update(sampler.observables(p, d, V));
  summary.update(sampler.resolution(p, d, V));
  if (!o.files.result.empty()) write_result(o.files.result, pj, summary, s, sampler, sample_interval);
  if (work_out) *work_out = sampler.work;
  return {RunStatus::done, summary};
}

}  // namespace
}  // namespace jamflow::sim

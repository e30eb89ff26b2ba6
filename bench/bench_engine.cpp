// Engine throughput in particle-steps per second (issue 3, "Speed"): sheared steps with the
// run's sampling (virial and kinetic sums every 10 steps, collision tracking every step),
// for the cases of the issue on 1 and 2 threads, plus whole runs (preparation included).
//
//   build-sim/bench/bench_engine --benchmark_counters_tabular=true

#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "sim/engine.hpp"
#include "sim/integrator.hpp"
#include "sim/preparation.hpp"
#include "sim/sampler.hpp"

using namespace jamflow::sim;

namespace {

struct Case {
  int N;
  double phi, e;
  const char* dispersity;
};

/// Prepared, sheared-in states, one per case (preparation is not what is measured here).
const State& prepared(const Case& c, const Parameters& p) {
  static std::map<std::tuple<int, double, double, std::string>, std::unique_ptr<State>> cache;
  auto key = std::make_tuple(c.N, c.phi, c.e, std::string(c.dispersity));
  auto& slot = cache[key];
  if (!slot) {
    const Derived d = derive(p);
    long long steps = 0;
    slot = std::make_unique<State>(prepare_state(p, d, auto_initial_temperature(p, d), steps));
    const SpringDashpot law{d.zeta};
    initial_forces(*slot, law, true);
    for (int k = 0; k < 2000; ++k) velocity_verlet_step(*slot, law, p.dt, false, true);  // leave the start
  }
  return *slot;
}

void sheared_steps(benchmark::State& bs, Case c) {
  const int threads = static_cast<int>(bs.range(0));
  const Parameters p = parameters_from_json(
      {{"N", c.N}, {"phi", c.phi}, {"e", c.e}, {"dispersity", c.dispersity}, {"tau_c", 1.11e-3}, {"threads", threads}});
  const Derived d = derive(p);
  State s = prepared(c, p);
  s.threads = threads;
  const SpringDashpot law{d.zeta};
  Sampler sampler(MeasureFlags::from(p.measure));
  long long steps = 0, builds0 = s.list.builds;
  for (auto _ : bs) {
    for (int k = 0; k < 100; ++k) {
      const bool sample = (++steps % p.sample_every) == 0;
      const PairSums sums = velocity_verlet_step(s, law, p.dt, sample, true);
      sampler.new_contacts += sums.new_contacts;
      if (sample) sampler.sample(s, sums, p.dt * p.sample_every);
    }
  }
  bs.counters["particle_steps_per_s"] = benchmark::Counter(static_cast<double>(c.N) * steps, benchmark::Counter::kIsRate);
  bs.counters["steps_per_build"] = static_cast<double>(steps) / std::max<long long>(1, s.list.builds - builds0);
  bs.counters["pairs_per_particle"] = static_cast<double>(s.list.i.size()) / c.N;
  bs.counters["Z"] = sampler.Z.values.empty() ? 0.0 : sampler.Z.values.back();
}

void whole_run(benchmark::State& bs, Case c) {
  const Parameters p = parameters_from_json({{"N", c.N}, {"phi", c.phi}, {"e", c.e}, {"dispersity", c.dispersity},
                                             {"tau_c", 1.11e-3}, {"strain_equil", 1.0}, {"strain_sample", 2.0}});
  double rate = 0;
  for (auto _ : bs) rate = run(p).summary["particle_steps_per_s"].get<double>();
  bs.counters["particle_steps_per_s"] = rate;
}

}  // namespace

BENCHMARK_CAPTURE(sheared_steps, bi_N2401_phi080, Case{2401, 0.80, 0.9, "bi"})->Arg(1)->Arg(2)->MinTime(2);
BENCHMARK_CAPTURE(sheared_steps, bi_N2401_phi084, Case{2401, 0.84, 0.9, "bi"})->Arg(1)->Arg(2)->MinTime(2);
BENCHMARK_CAPTURE(sheared_steps, mono_N2401_phi050, Case{2401, 0.50, 0.99, "mono"})->Arg(1)->Arg(2)->MinTime(2);
BENCHMARK_CAPTURE(sheared_steps, bi_N20000_phi080, Case{20000, 0.80, 0.9, "bi"})->Arg(1)->Arg(2)->MinTime(2);
BENCHMARK_CAPTURE(sheared_steps, bi_N200000_phi080, Case{200000, 0.80, 0.9, "bi"})->Arg(1)->Arg(2)->MinTime(3);
BENCHMARK_CAPTURE(whole_run, bi_N2401_phi080, Case{2401, 0.80, 0.9, "bi"})->Iterations(1)->Unit(benchmark::kSecond);

BENCHMARK_MAIN();

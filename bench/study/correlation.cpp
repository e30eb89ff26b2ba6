// Correlation strain and slow transient of T, P, S in long runs (issue 7, README "Run time
// against error": why mono φ = 0.5, e = 0.99 T* bars are too small). Each run samples from
// strain 0 (no discarded transient) to --strain; the output, per seed and observable:
//   - the mean in consecutive windows of --window strain (the transient: does it drift?),
//   - the integrated autocorrelation strain τ_int after --skip strain, by Sokal's windowed sum
//     (τ = Δ (1/2 + Σ_{k=1}^{M} ρ_k), M the first lag with M Δ ≥ 5 τ),
//   - the engine's blocking error of the mean over [skip, end] and its plateau flag.
//
//   correlation --state mono|bi80|bi84 --seeds 4 --strain 200 --skip 20 --window 4 [--N 2401] [--tau_c 1.11e-3]

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <unistd.h>
#include <string>
#include <vector>

#include "sim/block_average.hpp"
#include "sim/engine.hpp"
#include "sim/hdf5_file.hpp"

using namespace jamflow;

namespace {

/// Sokal's automatic window: τ_int in entries, and the window M used.
std::pair<double, long> tau_int(const std::vector<double>& x) {
  const std::size_t n = x.size();
  double m = 0;
  for (double v : x) m += v / n;
  double c0 = 0;
  for (double v : x) c0 += (v - m) * (v - m) / n;
  double tau = 0.5;
  for (std::size_t k = 1; k < n / 2; ++k) {
    double c = 0;
    for (std::size_t t = 0; t + k < n; ++t) c += (x[t] - m) * (x[t + k] - m);
    tau += c / (n * c0);  // the biased estimator: less noise at large lags
    if (static_cast<double>(k) >= 5 * tau) return {tau, static_cast<long>(k)};
  }
  return {tau, static_cast<long>(n / 2)};
}

}  // namespace

int main(int argc, char** argv) {
  std::string state = "mono";
  int seeds = 4, N = 2401;
  double strain = 200, skip = 20, window = 4, tau_c = 1.11e-3;
  for (int a = 1; a + 1 < argc; a += 2) {
    const std::string k = argv[a], v = argv[a + 1];
    if (k == "--state") state = v;
    else if (k == "--seeds") seeds = std::stoi(v);
    else if (k == "--strain") strain = std::stod(v);
    else if (k == "--skip") skip = std::stod(v);
    else if (k == "--window") window = std::stod(v);
    else if (k == "--N") N = std::stoi(v);
    else if (k == "--tau_c") tau_c = std::stod(v);
    else {
      std::cerr << "usage: correlation --state mono|bi80|bi84 --seeds 4 --strain 200 --skip 20 --window 4 [--N 2401] [--tau_c 1.11e-3]\n";
      return 2;
    }
  }
  nlohmann::json base = {{"N", N}, {"dt", 0.2}, {"tau_c", tau_c}, {"strain_equil", 0}, {"strain_sample", strain}};
  if (state == "mono") base.update({{"dispersity", "mono"}, {"phi", 0.5}, {"e", 0.99}});
  else if (state == "bi80") base.update({{"dispersity", "bi"}, {"phi", 0.80}, {"e", 0.9}});
  else base.update({{"dispersity", "bi"}, {"phi", 0.84}, {"e", 0.9}});
  const auto dir = std::filesystem::temp_directory_path() / ("jamflow-correlation-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::printf("# %s, %s\n# seed,obs,window_start,window_mean  |  seed,obs,tau_int_strain,M_strain,mean,err,converged\n",
              base.dump().c_str(), sim::engine_version().c_str());
  for (int seed = 1; seed <= seeds; ++seed) {
    base["seed"] = seed;
    const sim::Parameters p = sim::parameters_from_json(base);
    sim::RunOptions o;
    std::string file = "s";  // built in steps: g++ 12 warns falsely (-Wrestrict) on "s" + to_string
    file += std::to_string(seed);
    o.files.result = dir / (file + ".h5");
    const sim::RunOutcome out = sim::run(p, o);
    const double per_sample = out.summary["gamma_dot"].get<double>() * p.dt * p.sample_every;
    const sim::h5::Handle f = sim::h5::open_file(o.files.result);
    const sim::h5::Handle g = sim::h5::open_group(f.id(), "series");
    for (const char* name : {"T", "P", "S"}) {
      const std::vector<double> x = sim::h5::read_doubles(g.id(), name);
      // Entries are pooled in powers of two once the series is full (sim::Series).
      const double de = strain / static_cast<double>(x.size()), unit = per_sample * std::round(de / per_sample);
      const auto per_window = static_cast<std::size_t>(window / unit);
      for (std::size_t w = 0; per_window > 0 && (w + 1) * per_window <= x.size(); ++w) {
        double s = 0;
        for (std::size_t k = w * per_window; k < (w + 1) * per_window; ++k) s += x[k];
        std::printf("W,%d,%s,%g,%.8g\n", seed, name, w * window, s / per_window);
      }
      const std::vector<double> tail(x.begin() + static_cast<long>(skip / unit), x.end());
      const auto [tau, M] = tau_int(tail);
      const sim::MeanError m = sim::blocking_error(tail);
      std::printf("C,%d,%s,%.4g,%.4g,%.8g,%.4g,%d\n", seed, name, tau * unit, M * unit, m.mean, m.err, m.converged);
    }
    std::fflush(stdout);
  }
  std::filesystem::remove_all(dir);
  return 0;
}

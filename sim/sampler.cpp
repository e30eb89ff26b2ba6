#include "sim/sampler.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <tuple>

#include "sim/lees_edwards_box.hpp"
#include "sim/preparation.hpp"

namespace jamflow::sim {
namespace {

nlohmann::json value(const MeanError& m) { return {{"mean", m.mean}, {"err", m.err}}; }

/// `name` as {"mean", "err"} plus the top-level flag `<name>_err_converged` (false: the blocking
/// curve had no plateau, the error is a conservative estimate and the run is too short for it).
void put(nlohmann::json& j, const std::string& name, const MeanError& m) {
  j[name] = value(m);
  j[name + "_err_converged"] = m.converged;
}

MeanError scaled(MeanError m, double factor) {
  m.mean *= factor;
  m.err *= factor;
  return m;
}

/// E/T with E = ½ Σ_b w_b [(u_b − γ̇ y_b)² − δu_b²]: the kinetic energy per particle of the
/// time-averaged flow about the imposed profile γ̇ y (w_b the bin's share of the particles; δu_b²
/// takes out what the noise of the bin means adds). T of eq. S:calc is taken about γ̇ y, so it
/// counts this energy: a bent mean flow (composition bands, shear bands) raises T* and lowers P*
/// (bench/study/reference/results_mean_flow_n20000.md). Error to first order in the δu_b.
MeanError mean_flow_energy_ratio(const std::vector<MeanError>& u, const std::vector<double>& share,
                                 const std::vector<double>& y, double gamma_dot, double T) {
  double energy = 0, variance = 0;
  bool converged = true;
  for (std::size_t b = 0; b < u.size(); ++b) {
    const double deviation = u[b].mean - gamma_dot * y[b];
    energy += 0.5 * share[b] * (deviation * deviation - u[b].err * u[b].err);
    variance += std::pow(share[b] * deviation * u[b].err, 2);
    converged = converged && u[b].converged;
  }
  MeanError m;
  m.mean = energy / T;
  m.err = std::sqrt(variance) / T;
  m.converged = converged;
  return m;
}

}  // namespace

Sampler::Sampler(const MeasureFlags& f) : flags(f) {
  if (flags.profile) {
    profile_sum.resize(profile_bins);
    profile_count.resize(profile_bins);
  }
}

long long Sampler::samples() const {
  for (const Series* s : {&T, &Z, &rate})
    if (s->samples() > 0) return s->samples();
  return profile_sum.empty() ? 0 : profile_sum[0].samples();
}

void Sampler::sample(const State& s, const PairSums& sums, double interval, const PeculiarSums* kinetic) {
  const double V = s.L * s.L;
  if (needs_kinetics()) {
    PeculiarSums k;
    if (kinetic) k = *kinetic;
    else add_peculiar_sums(s, 0, s.N, k);
    const double p2 = k.p2, pxy = k.pxy;
    ++work.kinetic_samples;
    T.add(p2 / (2.0 * s.N));
    if (flags.stress) {
      P.add((sums.virial_trace + p2) / (2 * V));     // eq. P:ex
      S.add(-(sums.virial_xy + pxy) / V);            // eq. S:calc, S = γ̇ η
    }
  }
  if (flags.contacts) Z.add(2.0 * static_cast<double>(sums.contacts) / s.N);
  if (flags.collisions) {
    rate.add(2.0 * static_cast<double>(new_contacts) / (s.N * interval));
    new_contacts = 0;
  }
  if (flags.profile) {
    std::vector<double> sum(profile_bins, 0.0), count(profile_bins, 0.0);
    for (int k = 0; k < s.N; ++k) {
      const BoxedParticle q = boxed(s, k);
      int b = static_cast<int>((q.y / s.L + 0.5) * profile_bins);
      b = b < 0 ? 0 : (b >= profile_bins ? profile_bins - 1 : b);
      sum[b] += q.vx;
      count[b] += 1;
    }
    for (int b = 0; b < profile_bins; ++b) {
      profile_sum[b].add(sum[b]);
      profile_count[b].add(count[b]);
    }
    ++work.profile_samples;
  }
}

void Sampler::take_snapshot(const State& s, double strain) {
  Snapshot snap;
  snap.strain = strain;
  snap.x.resize(s.N), snap.y.resize(s.N), snap.diameter.resize(s.N);
  for (int k = 0; k < s.N; ++k) {  // in original particle order, inside the box
    const BoxedParticle q = boxed(s, k);
    snap.x[s.id[k]] = q.x;
    snap.y[s.id[k]] = q.y;
    snap.diameter[s.id[k]] = s.diameter[k];
  }
  snapshots.push_back(std::move(snap));
  ++work.snapshots;
}

namespace {

/// The ratios of means of DESIGN.md §2 whose errors come from the blocked jackknife.
struct Ratios {
  double n, g, rho, s0, t_c;  // number density, γ̇, material density ρ = n m / φ, s0, t_c
  double P_star(const std::vector<double>& m) const { return m[0] / (n * m[1]) - 1; }          // P, T
  double eta_star(const std::vector<double>& m) const { return (m[0] / g) / (rho * std::sqrt(2 * m[1]) * s0 / 2); }  // S, T
};

Ratios ratios_of(const Parameters& p, const Derived& d, double V) {
  const double n = p.N / V;
  return {n, d.gamma_dot, n / p.phi, mean_free_path_scale(p, d), d.t_c};
}

}  // namespace

nlohmann::json Sampler::observables(const Parameters& p, const Derived& d, double V) const {
  nlohmann::json j = nlohmann::json::object();
  const Ratios r = ratios_of(p, d, V);
  const double n = r.n, g = r.g, s0 = r.s0;
  if (flags.stress && !P.values.empty()) {
    const MeanError se = blocking_error(S.values);
    put(j, "pressure", blocking_error(P.values));
    put(j, "shear_stress", se);
    put(j, "viscosity", scaled(se, 1 / g));
    // Ratios of means with blocked-jackknife errors (DESIGN.md §2), the level and the plateau
    // test from the linearised series of each ratio (ratio_error).
    put(j, "P_star", ratio_error({&P.values, &T.values}, [&](const std::vector<double>& m) { return r.P_star(m); }));
    put(j, "eta_star", ratio_error({&S.values, &T.values}, [&](const std::vector<double>& m) { return r.eta_star(m); }));
    put(j, "omega", ratio_error({&S.values, &T.values}, [&](const std::vector<double>& m) { return g * m[0] / (n * m[1]); }));
    put(j, "tau_omega_star", ratio_error({&S.values, &T.values}, [&](const std::vector<double>& m) { return n * m[1] / m[0]; }));
    put(j, "tau_c_omega_star",
        ratio_error({&S.values, &T.values}, [&](const std::vector<double>& m) { return d.t_c * g * m[0] / (n * m[1]); }));
  }
  if (flags.temperature && !T.values.empty()) {
    const MeanError te = blocking_error(T.values);
    put(j, "T", te);
    put(j, "T_star", scaled(te, (1 - p.e * p.e) / (g * g * s0 * s0)));
    // (Not for a run without thermal motion, T = 0: no share to give.)
    if (flags.profile && te.mean > 0) {
      std::vector<double> share, y;
      for (std::size_t b = 0; b < profile_count.size(); ++b) {
        share.push_back(series_mean(profile_count[b].values) / p.N);
        y.push_back(bin_centre(b, std::sqrt(V)));
      }
      put(j, "mean_flow_energy_ratio", mean_flow_energy_ratio(bin_velocities(), share, y, d.gamma_dot, te.mean));
    }
  }
  if (flags.contacts && !Z.values.empty()) put(j, "Z", blocking_error(Z.values));
  if (flags.collisions && !rate.values.empty()) {
    const MeanError re = blocking_error(rate.values);
    put(j, "collision_rate", re);
    put(j, "tau_E_star", ratio_error({&rate.values}, [&](const std::vector<double>& m) { return g / m[0]; }));
    put(j, "tau_cE_star", scaled(re, d.t_c));
  }
  return j;
}

namespace {

/// A headline observable as the adaptive stop and the summary's resolution see it: its series
/// length, the Γ-method τ_int of a prefix of k entries (of the linearised series for the ratios,
/// whose error is that series' to first order) and the prefix's reported relative error.
struct Headline {
  std::vector<std::string> names;  ///< the summary's names for it (T: T and T*)
  std::size_t n;
  std::function<double(std::size_t)> tau, rel_err;
  bool ratio_with_T = false;       ///< a ratio of means with ⟨T⟩ (P*, η*)
  const Series* series = nullptr;  ///< the series itself, for a plain mean (T, Z, rate)
};

/// The headline observables P*, η*, T, Z, collision rate that `measure` asks for (T* and the
/// other ratios follow T, S). The functions read the sampler's series: valid while it lives.
std::vector<Headline> headlines_of(const Sampler& sm, const Ratios& r) {
  std::vector<Headline> out;
  auto head = [](const Series& s, std::size_t k) {
    return std::vector<double>(s.values.begin(), s.values.begin() + static_cast<long>(k));
  };
  auto rel = [](const MeanError& m) {
    return m.mean != 0 ? std::abs(m.err / m.mean) : std::numeric_limits<double>::infinity();
  };
  const MeasureFlags& f = sm.flags;
  using Names = std::vector<std::string>;
  for (const auto& [s, on, names] : {std::tuple{&sm.T, f.temperature, Names{"T", "T_star"}},
                                     std::tuple{&sm.Z, f.contacts, Names{"Z"}},
                                     std::tuple{&sm.rate, f.collisions, Names{"collision_rate"}}})
    if (on && !s->values.empty())
      out.push_back({names, s->values.size(), [s](std::size_t k) { return gamma_tau_int(s->values, k); },
                     [s, head, rel](std::size_t k) { return rel(blocking_error(head(*s, k))); }, false, s});
  auto ratio = [&](const char* name, const Series* a, std::function<double(const std::vector<double>&)> of) {
    const Series* T = &sm.T;
    out.push_back({{name}, a->values.size(),
                   [a, T, of, head](std::size_t k) {
                     const auto ak = head(*a, k), Tk = head(*T, k);
                     const std::vector<double> z = linearised({&ak, &Tk}, of);
                     return gamma_tau_int(z, z.size());
                   },
                   [a, T, of, head, rel](std::size_t k) {
                     const auto ak = head(*a, k), Tk = head(*T, k);
                     return rel(ratio_error({&ak, &Tk}, of));
                   },
                   true});
  };
  if (f.stress && !sm.P.values.empty()) {
    ratio("P_star", &sm.P, [r](const std::vector<double>& m) { return r.P_star(m); });
    ratio("eta_star", &sm.S, [r](const std::vector<double>& m) { return r.eta_star(m); });
  }
  return out;
}

}  // namespace

nlohmann::json Sampler::resolution(const Parameters& p, const Derived& d, double V) const {
  nlohmann::json j = nlohmann::json::object();
  // A ratio with ⟨T⟩ in it (P*, η*) is resolved only with T: its linearised series carries T's
  // slow mode at a small weight that the Γ window closes before (mono φ 0.50, N = 20000,
  // strain 64: P* spans ~75000 of its τ_int, T ~25, and P*'s bars are 1.8× small, following
  // T). T's series is kept whenever stress is measured, a headline or not (`measure` without
  // `temperature`), so it is judged here once, for T itself and for the ratios.
  const bool T_resolved =
      T.values.empty() || resolved(T.values.size(), [this](std::size_t k) { return gamma_tau_int(T.values, k); });
  for (const Headline& h : headlines_of(*this, ratios_of(p, d, V))) {
    const double tau = h.tau(h.n);
    const double span = std::isfinite(tau) && tau > 0 ? static_cast<double>(h.n) / tau : 0.0;
    const bool ok = h.series == &T ? T_resolved : resolved(h.n, h.tau) && (!h.ratio_with_T || T_resolved);
    for (const std::string& name : h.names) {
      j[name + "_correlation_times"] = span;
      j[name + "_err_resolved"] = ok;
    }
  }
  return j;
}

double Sampler::worst_relative_error(const Parameters& p, const Derived& d, double V) const {
  const std::vector<Headline> headlines = headlines_of(*this, ratios_of(p, d, V));
  // The span tests first: they cost O(n) each, the errors (blocking, jackknife) several times
  // that, and while any series is unresolved (most looks at mono) no error is needed.
  for (const Headline& h : headlines)
    if (!resolved(h.n, h.tau)) return std::numeric_limits<double>::infinity();
  double worst = 0;
  for (const Headline& h : headlines) {
    worst = std::max(worst, projected_relative_error(h.n, h.rel_err));
    if (!std::isfinite(worst)) break;
  }
  return worst;
}

std::vector<MeanError> Sampler::bin_velocities() const {
  std::vector<MeanError> u;
  for (std::size_t b = 0; b < profile_sum.size(); ++b)
    u.push_back(ratio_error({&profile_sum[b].values, &profile_count[b].values},
                            [](const std::vector<double>& m) { return m[1] > 0 ? m[0] / m[1] : 0.0; }));
  return u;
}

VelocityProfile Sampler::profile(double L) const {
  VelocityProfile v;
  const std::vector<MeanError> u = bin_velocities();
  for (std::size_t b = 0; b < u.size(); ++b) {
    v.y.push_back(bin_centre(b, L));
    v.u.push_back(u[b].mean);
    v.u_err.push_back(u[b].err);
  }
  return v;
}

}  // namespace jamflow::sim

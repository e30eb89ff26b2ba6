#include "sim/sampler.hpp"

#include <cmath>
#include <limits>

#include "sim/lees_edwards_box.hpp"
#include "sim/preparation.hpp"

namespace jamflow::sim {
namespace {

nlohmann::json value(const MeanError& m) { return {{"mean", m.mean}, {"err", m.err}}; }

int level_of(const Series& s) { return blocking_error(s.values).level; }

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

void Sampler::sample(const State& s, const PairSums& sums, double interval) {
  const double V = s.L * s.L;
  if (needs_kinetics()) {
    // Peculiar momenta p_i = m (v_i − γ̇ y_i e_x) (eq. P:ex).
    double p2 = 0, pxy = 0;
    for (int k = 0; k < s.N; ++k) {
      const double px = s.vx[k] - s.gamma_dot * s.y[k];
      p2 += px * px + s.vy[k] * s.vy[k];
      pxy += px * s.vy[k];
    }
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

nlohmann::json Sampler::observables(const Parameters& p, const Derived& d, double V) const {
  nlohmann::json j = nlohmann::json::object();
  const double n = p.N / V, g = d.gamma_dot, s0 = mean_free_path_scale(p, d);
  if (flags.stress && !P.values.empty()) {
    const int lv = std::max({level_of(P), level_of(S), level_of(T)});
    const MeanError pe = blocking_error(P.values), se = blocking_error(S.values);
    j["pressure"] = value(pe);
    j["shear_stress"] = value(se);
    j["viscosity"] = value({se.mean / g, se.err / g, se.level});
    // Ratios of means with blocked-jackknife errors (DESIGN.md §2).
    j["P_star"] = value(blocked_jackknife({&P.values, &T.values}, lv,
                                          [&](const std::vector<double>& m) { return m[0] / (n * m[1]) - 1; }));
    const double rho = n / p.phi;  // material density ρ = n m / φ
    j["eta_star"] = value(blocked_jackknife({&S.values, &T.values}, lv, [&](const std::vector<double>& m) {
      return (m[0] / g) / (rho * std::sqrt(2 * m[1]) * s0 / 2);
    }));
    j["omega"] = value(blocked_jackknife({&S.values, &T.values}, lv,
                                         [&](const std::vector<double>& m) { return g * m[0] / (n * m[1]); }));
    j["tau_omega_star"] = value(blocked_jackknife({&S.values, &T.values}, lv,
                                                  [&](const std::vector<double>& m) { return n * m[1] / m[0]; }));
    j["tau_c_omega_star"] = value(blocked_jackknife(
        {&S.values, &T.values}, lv, [&](const std::vector<double>& m) { return d.t_c * g * m[0] / (n * m[1]); }));
  }
  if (flags.temperature && !T.values.empty()) {
    const MeanError te = blocking_error(T.values);
    const double scale = (1 - p.e * p.e) / (g * g * s0 * s0);
    j["T"] = value(te);
    j["T_star"] = value({te.mean * scale, te.err * scale, te.level});
  }
  if (flags.contacts && !Z.values.empty()) j["Z"] = value(blocking_error(Z.values));
  if (flags.collisions && !rate.values.empty()) {
    const MeanError re = blocking_error(rate.values);
    j["collision_rate"] = value(re);
    j["tau_E_star"] = value(blocked_jackknife({&rate.values}, re.level,
                                              [&](const std::vector<double>& m) { return g / m[0]; }));
    j["tau_cE_star"] = value({re.mean * d.t_c, re.err * d.t_c, re.level});
  }
  return j;
}

double Sampler::worst_relative_error(const Parameters& p, const Derived& d, double V) const {
  const nlohmann::json j = observables(p, d, V);
  double worst = 0;
  for (const char* key : {"P_star", "eta_star", "T", "Z", "collision_rate"}) {
    if (!j.contains(key)) continue;
    const double m = j[key]["mean"].get<double>(), e = j[key]["err"].is_number() ? j[key]["err"].get<double>() : NAN;
    if (!std::isfinite(e) || m == 0) return std::numeric_limits<double>::infinity();
    worst = std::max(worst, std::abs(e / m));
  }
  return worst;
}

VelocityProfile Sampler::profile(double L) const {
  VelocityProfile v;
  for (int b = 0; b < static_cast<int>(profile_sum.size()); ++b) {
    v.y.push_back(((b + 0.5) / profile_bins - 0.5) * L);
    const int lv = std::max(level_of(profile_sum[b]), level_of(profile_count[b]));
    const MeanError u = blocked_jackknife({&profile_sum[b].values, &profile_count[b].values}, lv,
                                          [](const std::vector<double>& m) { return m[1] > 0 ? m[0] / m[1] : 0.0; });
    v.u.push_back(u.mean);
    v.u_err.push_back(u.err);
  }
  return v;
}

}  // namespace jamflow::sim

#include "sim/sampler.hpp"

#include <cmath>
#include <limits>
#include <string>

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
    const MeanError se = blocking_error(S.values);
    put(j, "pressure", blocking_error(P.values));
    put(j, "shear_stress", se);
    put(j, "viscosity", scaled(se, 1 / g));
    // Ratios of means with blocked-jackknife errors (DESIGN.md §2), the level and the plateau
    // test from the linearised series of each ratio (ratio_error).
    put(j, "P_star", ratio_error({&P.values, &T.values}, [&](const std::vector<double>& m) { return m[0] / (n * m[1]) - 1; }));
    const double rho = n / p.phi;  // material density ρ = n m / φ
    put(j, "eta_star", ratio_error({&S.values, &T.values}, [&](const std::vector<double>& m) {
          return (m[0] / g) / (rho * std::sqrt(2 * m[1]) * s0 / 2);
        }));
    put(j, "omega", ratio_error({&S.values, &T.values}, [&](const std::vector<double>& m) { return g * m[0] / (n * m[1]); }));
    put(j, "tau_omega_star", ratio_error({&S.values, &T.values}, [&](const std::vector<double>& m) { return n * m[1] / m[0]; }));
    put(j, "tau_c_omega_star",
        ratio_error({&S.values, &T.values}, [&](const std::vector<double>& m) { return d.t_c * g * m[0] / (n * m[1]); }));
  }
  if (flags.temperature && !T.values.empty()) {
    const MeanError te = blocking_error(T.values);
    put(j, "T", te);
    put(j, "T_star", scaled(te, (1 - p.e * p.e) / (g * g * s0 * s0)));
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

double Sampler::worst_relative_error(const Parameters& p, const Derived& d, double V) const {
  const nlohmann::json j = observables(p, d, V);
  double worst = 0;
  for (const char* key : {"P_star", "eta_star", "T", "Z", "collision_rate"}) {
    if (!j.contains(key)) continue;
    // An error without a plateau is not an error to stop on (the run is too short to know it).
    if (!j[std::string(key) + "_err_converged"].get<bool>()) return std::numeric_limits<double>::infinity();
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
    const MeanError u = ratio_error({&profile_sum[b].values, &profile_count[b].values},
                                    [](const std::vector<double>& m) { return m[1] > 0 ? m[0] / m[1] : 0.0; });
    v.u.push_back(u.mean);
    v.u_err.push_back(u.err);
  }
  return v;
}

}  // namespace jamflow::sim

#include "sim/preparation.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "sim/integrator.hpp"
#include "sim/lees_edwards_box.hpp"
#include "sim/neighbour_list.hpp"
#include "sim/overlap_removal.hpp"
#include "sim/result_file.hpp"

namespace jamflow::sim {
namespace {

double g2(double phi) { return (1 - 7 * phi / 16) / ((1 - phi) * (1 - phi)); }  // Henderson

void draw_velocities(State& s, gsl_rng* rng, double T0) {
  for (int k = 0; k < s.N; ++k) {
    s.vx[k] = gsl_ran_gaussian(rng, 1.0);
    s.vy[k] = gsl_ran_gaussian(rng, 1.0);
  }
  double mx = 0, my = 0;
  for (int k = 0; k < s.N; ++k) mx += s.vx[k], my += s.vy[k];
  mx /= s.N, my /= s.N;
  double k2 = 0;
  for (int k = 0; k < s.N; ++k) {
    s.vx[k] -= mx, s.vy[k] -= my;
    k2 += s.vx[k] * s.vx[k] + s.vy[k] * s.vy[k];
  }
  // T = Σ|v|²/(2N) exactly T0.
  const double scale = k2 > 0 ? std::sqrt(2.0 * s.N * T0 / k2) : 0.0;
  for (int k = 0; k < s.N; ++k) s.vx[k] *= scale, s.vy[k] *= scale;
}

}  // namespace

double mean_free_path_scale(const Parameters& p, const Derived& d) {
  const double small = p.dispersity == "bi" ? p.size_ratio : 1.0;
  const double mean_diameter = (d.N_small * small + (p.N - d.N_small)) / static_cast<double>(p.N);
  return std::sqrt(2 * std::numbers::pi) * mean_diameter / 8;
}

double auto_initial_temperature(const Parameters& p, const Derived& d) {
  const double phi = std::min(p.phi, 0.65), c_eta = 0.037, phi_eta = 0.71;
  const double g = g2(phi);
  const double eta_E = 1 / g + 2 * phi + (1 + 8 / std::numbers::pi) * phi * phi * g;  // eq. etaE:eq
  const double eta_K = (1 + c_eta / (phi_eta - phi) * std::pow(phi / phi_eta, 3)) * eta_E;  // eq. etaK:eq
  const double T_K = eta_K / (phi * phi * g);  // eq. TK
  const double s0 = mean_free_path_scale(p, d);
  const double cap = 1e-3;
  if (p.e >= 1) return cap;
  return std::min(cap, T_K * d.gamma_dot * d.gamma_dot * s0 * s0 / (1 - p.e * p.e));
}

void impose_shear_profile(State& s, double gamma_dot) {
  for (int k = 0; k < s.N; ++k) s.vx[k] += gamma_dot * s.y(k);
  s.gamma_dot = gamma_dot;
}

State prepare_state(const Parameters& p, const Derived& d, double T0, long long& steps, OverlapRemoval* removal) {
  std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937), &gsl_rng_free);
  gsl_rng_set(rng.get(), static_cast<unsigned long>(p.seed));
  State s;
  s.resize(p.N);
  s.L = d.L;
  s.list.skin = p.skin;
  const double small = p.dispersity == "bi" ? p.size_ratio : 1.0;
  for (int k = 0; k < p.N; ++k) {
    s.diameter[k] = k < d.N_small ? small : 1.0;
    s.x(k) = gsl_rng_uniform(rng.get()) * d.L;
    s.y(k) = (gsl_rng_uniform(rng.get()) - 0.5) * d.L;
  }
  build_neighbour_list(s);
  const OverlapRemoval relaxed = remove_overlaps(s);
  if (removal) *removal = relaxed;
  steps = relaxed.iterations;

  // Unsheared elastic MD (ζ = 0, γ̇ = 0) for 100 time units, then back to exactly T0.
  draw_velocities(s, rng.get(), T0);
  const SpringDashpot elastic{0.0};
  initial_forces(s, elastic, false);
  const long long md_steps = static_cast<long long>(std::ceil(100.0 / p.dt));
  for (long long k = 0; k < md_steps; ++k) velocity_verlet_step(s, elastic, p.dt, false, false);
  steps += md_steps;
  double k2 = 0;
  for (int k = 0; k < s.N; ++k) k2 += s.vx[k] * s.vx[k] + s.vy[k] * s.vy[k];
  if (k2 > 0) {
    const double scale = std::sqrt(2.0 * s.N * T0 / k2);
    for (int k = 0; k < s.N; ++k) s.vx[k] *= scale, s.vy[k] *= scale;
  }
  impose_shear_profile(s, d.gamma_dot);
  return s;
}

State continue_from(const Parameters& p, const Derived& d, const std::string& result_h5) {
  FinalState f = read_final_state(result_h5);
  if (static_cast<int>(f.x.size()) != p.N)
    throw std::runtime_error("initial_state " + result_h5 + ": holds " + std::to_string(f.x.size()) +
                             " particles, this run has N = " + std::to_string(p.N));
  State s;
  s.resize(p.N);
  s.L = d.L;
  s.list.skin = p.skin;
  const double scale = d.L / f.L;
  for (int k = 0; k < p.N; ++k) {
    s.diameter[k] = f.diameter[k];
    const double peculiar = f.vx[k] - f.gamma_dot * f.y[k];
    s.x(k) = f.x[k] * scale;
    s.y(k) = f.y[k] * scale;
    s.vx[k] = peculiar;
    s.vy[k] = f.vy[k];
  }
  s.offset = f.offset * scale;
  for (int k = 0; k < p.N; ++k) wrap_into_box(s, k);
  build_neighbour_list(s);
  impose_shear_profile(s, d.gamma_dot);
  return s;
}

}  // namespace jamflow::sim

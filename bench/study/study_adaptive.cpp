// Adaptive stop against a fixed strain (README "Adaptive stop against a fixed strain"). For each
// state point and seed: the adaptive run (target_rel_error, the engine's stop rule) and fixed
// runs of the same seed and transient (group adaptive_fixed). A run's worst relative error
// falls as c / √strain; c from the longest fixed run of each seed gives the fixed strain that
// reaches the target for that seed, (c / target)², and its CPU from the state's cost line.
// A fixed strain must be chosen before the runs: for every seed it is the largest of them.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <ostream>

#include "study_analysis.hpp"

namespace jamflow::study {
namespace {

struct Seeded {
  int seed;
  double equil;
  const RunRecord* run;
};

/// χ²/dof of the seed means about their mean with the reported bars.
double chi2_dof(const std::vector<Seeded>& v, const std::string& obs) {
  double m = 0, chi2 = 0;
  int n = 0;
  for (const Seeded& s : v)
    if (auto it = s.run->obs.find(obs); it != s.run->obs.end()) m += it->second.mean, ++n;
  if (n < 2) return NAN;
  m /= n;
  for (const Seeded& s : v) {
    const Value x = s.run->obs.at(obs);
    chi2 += (x.mean - m) * (x.mean - m) / (x.err * x.err);
  }
  return chi2 / (n - 1);
}

/// Scatter of one run over seeds, relative to the mean.
double rel_sd(const std::vector<Seeded>& v, const std::string& obs) {
  double m = 0, ss = 0;
  for (const Seeded& s : v) m += s.run->obs.at(obs).mean / v.size();
  for (const Seeded& s : v) ss += std::pow(s.run->obs.at(obs).mean - m, 2) / (v.size() - 1);
  return std::sqrt(ss) / std::abs(m);
}

}  // namespace

void analyse_adaptive(const Plan& plan, const std::map<std::string, RunRecord>& runs, const std::filesystem::path& dir,
                      std::ostream& md) {
  const double tgt = plan.adaptive_target;
  AtomicText ad(dir / "adaptive.csv"), per(dir / "adaptive_seeds.csv");
  ad << "state,target,seeds,stopped,adaptive_strain_mean,adaptive_strain_max,adaptive_cpu_s_mean,adaptive_worst_rel_max,"
        "adaptive_chi2dof_P,adaptive_chi2dof_eta,adaptive_chi2dof_T,adaptive_sd_P,adaptive_sd_eta,adaptive_sd_T,"
        "fixed_strain_median,fixed_strain_max,fixed_cpu_s_median,fixed_cpu_s_max,seeds_adaptive_cheaper,adaptive_cpu_s_line_mean\n";
  per << "state,seed,adaptive_strain,adaptive_cpu_s,fixed_strain,fixed_cpu_s,adaptive_cpu_s_line\n";
  md << "\n#### adaptive stop (target " << tgt << ") against fixed strain (groups adaptive, adaptive_fixed)\n\n"
     << "| state | seeds stopped before strain_max | adaptive sampled strain mean (max) | CPU s/run | χ²/dof P* / η* / T* "
        "| seed sd % P* / η* / T* | fixed strain, median (every) seed | CPU s/run | seeds where adaptive is cheaper "
        "| adaptive CPU s/run on the fixed runs' cost line |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
  struct StateSums {
    double adaptive_cpu = 0, adaptive_line = 0, icpt = 0, slope = 0, equil = 0;
    int seeds = 0;
    double fixed_max = 0;
  };
  std::map<std::string, StateSums> sums;
  std::map<std::string, std::vector<std::pair<double, std::vector<Seeded>>>> fixed_by_state;  // per fixed strain
  for (const StatePoint& st : plan.states) {
    std::map<int, Seeded> adaptive;
    std::map<double, std::vector<Seeded>> fixed;
    for (const Group& g : plan.groups) {
      if (g.name != "adaptive" && g.name != "adaptive_fixed") continue;
      for (const std::string& key : g.keys) {
        const Job* job = plan.find(key);
        auto it = runs.find(key);
        if (!job || job->state != st.name || it == runs.end() || it->second.status != "done") continue;
        const Seeded s{job->params.at("seed").get<int>(), job->params.at("strain_equil").get<double>(), &it->second};
        if (g.name == "adaptive") adaptive.emplace(s.seed, s);
        else fixed[job->params.at("strain_sample").get<double>()].push_back(s);
      }
    }
    if (adaptive.empty() || fixed.size() < 2) continue;
    // Least-squares cost line over the fixed runs: intercept = preparation, slope = CPU per strain.
    double mx = 0, my = 0, sxy = 0, sxx = 0;
    int n = 0;
    for (const auto& [v, list] : fixed)
      for (const Seeded& s : list) mx += s.equil + s.run->strain_sampled, my += s.run->cpu_s, ++n;
    mx /= n, my /= n;
    for (const auto& [v, list] : fixed)
      for (const Seeded& s : list) {
        const double x = s.equil + s.run->strain_sampled - mx;
        sxy += x * (s.run->cpu_s - my), sxx += x * x;
      }
    StateSums& sum = sums[st.name];
    sum.slope = sxy / sxx, sum.icpt = my - sum.slope * mx;
    const auto cost = [&](double equil, double strain) { return sum.icpt + sum.slope * (equil + strain); };
    // c of each seed from its longest fixed run, where the bar is most trustworthy.
    const auto& [longest, list] = *fixed.rbegin();
    std::map<int, double> fixed_strain;
    for (const Seeded& s : list) fixed_strain[s.seed] = std::pow(s.run->worst_rel_error * std::sqrt(longest) / tgt, 2);
    std::vector<double> fs, ad_strain;
    std::vector<Seeded> ad_list;
    int stopped = 0, cheaper = 0;
    // The CPU the adaptive runs would have cost on the fixed runs' cost line: the comparison in
    // strain, free of a changed engine speed or load between the two sets of runs.
    double cpu = 0, worst = 0, line = 0;
    for (const auto& [seed, s] : adaptive) {
      ad_list.push_back(s);
      const double cap = plan.find(s.run->key)->params.at("strain_max").get<double>();
      stopped += s.run->strain_sampled < cap - 1e-6;
      cpu += s.run->cpu_s / adaptive.size();
      line += cost(s.equil, s.run->strain_sampled) / adaptive.size();
      worst = std::max(worst, s.run->worst_rel_error);
      ad_strain.push_back(s.run->strain_sampled);
      if (!fixed_strain.count(seed)) continue;
      const double f = fixed_strain[seed];
      fs.push_back(f);
      cheaper += s.run->cpu_s < cost(s.equil, f);
      per << st.name << ',' << seed << ',' << s.run->strain_sampled << ',' << s.run->cpu_s << ',' << f << ','
          << cost(s.equil, f) << ',' << cost(s.equil, s.run->strain_sampled) << '\n';
    }
    if (fs.empty()) continue;
    std::sort(fs.begin(), fs.end());
    const double f_med = fs[fs.size() / 2], f_max = fs.back(), equil = ad_list.front().equil;
    double s_mean = 0;
    for (double v : ad_strain) s_mean += v / ad_strain.size();
    sum.adaptive_cpu = cpu * adaptive.size(), sum.adaptive_line = line * adaptive.size(), sum.seeds = static_cast<int>(adaptive.size()), sum.equil = equil,
    sum.fixed_max = f_max;
    const double cP = chi2_dof(ad_list, "P_star"), cE = chi2_dof(ad_list, "eta_star"), cT = chi2_dof(ad_list, "T_star");
    const double sP = rel_sd(ad_list, "P_star"), sE = rel_sd(ad_list, "eta_star"), sT = rel_sd(ad_list, "T_star");
    ad << st.name << ',' << tgt << ',' << adaptive.size() << ',' << stopped << ',' << s_mean << ','
       << *std::max_element(ad_strain.begin(), ad_strain.end()) << ',' << cpu << ',' << worst << ',' << cP << ',' << cE
       << ',' << cT << ',' << sP << ',' << sE << ',' << sT << ',' << f_med << ',' << f_max << ',' << cost(equil, f_med)
       << ',' << cost(equil, f_max) << ',' << cheaper << ',' << line << '\n';
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "| %s | %d of %zu | %.1f (%.1f) | %.3g | %.2f / %.2f / %.2f | %.2f / %.2f / %.2f | %.1f (%.1f) | %.3g (%.3g) | "
                  "%d of %zu | %.3g |\n",
                  st.name.c_str(), stopped, adaptive.size(), s_mean, *std::max_element(ad_strain.begin(), ad_strain.end()), cpu,
                  cP, cE, cT, 100 * sP, 100 * sE, 100 * sT, f_med, f_max, cost(equil, f_med), cost(equil, f_max), cheaper,
                  fs.size(), line);
    md << buf;
    for (const auto& [v, l] : fixed) fixed_by_state[st.name].push_back({v, l});
  }
  // One fixed strain for every state point must be that of the hardest seed of the hardest one.
  double all_max = 0, ad_sum = 0, ad_line = 0, fixed_sum = 0;
  for (const auto& [name, s] : sums) all_max = std::max(all_max, s.fixed_max);
  for (const auto& [name, s] : sums) {
    ad_sum += s.adaptive_cpu;
    ad_line += s.adaptive_line;
    fixed_sum += s.seeds * (s.icpt + s.slope * (s.equil + all_max));
  }
  ad << "all,,,,,,," << ad_sum << ",,,,,,,," << all_max << ",," << fixed_sum << ",," << ad_line << "\n";
  char buf[256];
  std::snprintf(buf, sizeof buf, "| all states and seeds, one fixed strain | | | %.4g (sum) | | | (%.1f) | %.4g (sum) | | %.4g (sum) |\n",
                ad_sum, all_max, fixed_sum, ad_line);
  md << buf;
  // Are the fixed runs' bars right? The same seeds at each fixed strain (mono T* needs ≳ 32 τ_int).
  md << "\n#### error-bar validation of the fixed runs of the adaptive comparison (χ²/dof over seeds)\n\n"
        "| state | strain_sample | P* | η* | T* | seed sd % T* | T* err/run % |\n|---|---|---|---|---|---|---|\n";
  for (const auto& [name, list] : fixed_by_state)
    for (const auto& [v, l] : list) {
      double e = 0;
      for (const Seeded& s : l) e += std::pow(s.run->obs.at("T_star").err / s.run->obs.at("T_star").mean, 2) / l.size();
      std::snprintf(buf, sizeof buf, "| %s | %g | %.2f | %.2f | %.2f | %.2f | %.2f |\n", name.c_str(), v,
                    chi2_dof(l, "P_star"), chi2_dof(l, "eta_star"), chi2_dof(l, "T_star"), 100 * rel_sd(l, "T_star"),
                    100 * std::sqrt(e));
      md << buf;
    }
  ad.commit();
  per.commit();
}

}  // namespace jamflow::study

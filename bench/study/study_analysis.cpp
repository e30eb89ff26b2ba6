#include "study_analysis.hpp"

#include "campaign/atomic_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

namespace jamflow::study {

namespace {

/// The seed ensemble of one (group, state, knob value) for one observable.
struct CellStat {
  int n = 0;
  double mean = NAN, se_spread = NAN;  ///< mean of the seed means, and its spread error sd/√n
  double err_run = NAN;                ///< typical error bar of one run: rms of the reported errors
  double se_reported = NAN;            ///< error of the mean from the reported bars: √Σerr² / n
  double sd = NAN;                     ///< scatter of one run over seeds (sample standard deviation)
  /// Error of the mean used for biases: the larger of the reported-bar and the seed-spread
  /// error, because the reported bar is too small where the series is correlated longer than
  /// the engine's blocks (χ²/dof ≫ 1, mono φ = 0.5 T*).
  double se_mean = NAN;
  double chi2 = 0;                     ///< Σ (x_i − x̄)² / err_i², n − 1 degrees of freedom
};

struct Cell {
  std::string group, state;
  double value = 0;
  std::vector<const RunRecord*> runs;
  std::map<std::string, CellStat> stat;
  double cpu_s = 0, wall_s = 0, particle_steps = 0, strain_sampled = 0, worst_rel = 0;
};

CellStat stat_of(const std::vector<const RunRecord*>& runs, const std::string& name) {
  CellStat c;
  std::vector<Value> v;
  for (const RunRecord* r : runs)
    if (auto it = r->obs.find(name); it != r->obs.end() && std::isfinite(it->second.mean)) v.push_back(it->second);
  c.n = static_cast<int>(v.size());
  if (c.n == 0) return c;
  double s = 0, e2 = 0;
  for (const Value& x : v) s += x.mean, e2 += x.err * x.err;
  c.mean = s / c.n;
  c.err_run = std::sqrt(e2 / c.n);
  c.se_reported = std::sqrt(e2) / c.n;
  double ss = 0;
  for (const Value& x : v) {
    ss += (x.mean - c.mean) * (x.mean - c.mean);
    if (x.err > 0) c.chi2 += (x.mean - c.mean) * (x.mean - c.mean) / (x.err * x.err);
  }
  c.se_spread = c.n > 1 ? std::sqrt(ss / (c.n - 1) / c.n) : NAN;
  c.sd = c.n > 1 ? std::sqrt(ss / (c.n - 1)) : NAN;
  c.se_mean = c.n > 1 ? std::max(c.se_reported, c.se_spread) : c.se_reported;
  return c;
}

double knob_value(const Job& job, const std::string& knob) { return job.params.at(knob).get<double>(); }

/// All cells of the plan, keyed by group, state and knob value.
std::map<std::tuple<std::string, std::string, double>, Cell> make_cells(const Plan& plan,
                                                                        const std::map<std::string, RunRecord>& runs) {
  std::map<std::tuple<std::string, std::string, double>, Cell> cells;
  for (const Group& g : plan.groups)
    for (const std::string& key : g.keys) {
      const Job* job = plan.find(key);
      auto it = runs.find(key);
      if (!job || it == runs.end() || it->second.status != "done") continue;
      const double v = knob_value(*job, g.knob);
      Cell& c = cells[{g.name, job->state, v}];
      c.group = g.name, c.state = job->state, c.value = v;
      c.runs.push_back(&it->second);
    }
  for (auto& [k, c] : cells) {
    for (const auto& name : recorded_observables) c.stat[name] = stat_of(c.runs, name);
    for (const RunRecord* r : c.runs) {
      c.cpu_s += r->cpu_s / c.runs.size();
      c.wall_s += r->wall_s / c.runs.size();
      c.particle_steps += r->particle_steps / c.runs.size();
      c.strain_sampled += r->strain_sampled / c.runs.size();
      c.worst_rel = std::max(c.worst_rel, r->worst_rel_error);
    }
  }
  return cells;
}

struct Bias {
  double rel = NAN, rel_err = NAN;
};

/// Marks the non-dominated points (lower cost and lower error) per state and observable: the
/// table of points with its last column (on_front) filled in.
std::string mark_pareto_front(const std::string& points) {
  std::istringstream in(points);
  std::string header, line;
  std::getline(in, header);
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    rows.push_back(f);
  }
  std::ostringstream out;
  out << header << '\n';
  for (const auto& r : rows) {
    bool dominated = false;
    for (const auto& o : rows)
      if (&o != &r && o[0] == r[0] && o[1] == r[1] && std::stod(o[4]) <= std::stod(r[4]) &&
          std::stod(o[6]) < std::stod(r[6]))
        dominated = true;
    for (std::size_t k = 0; k + 1 < r.size(); ++k) out << r[k] << ',';
    out << (dominated ? 0 : 1) << '\n';
  }
  return out.str();
}

}  // namespace

void analyse(const Plan& plan, const std::map<std::string, RunRecord>& runs, const std::filesystem::path& dir) {
  auto cells = make_cells(plan, runs);
  auto find_cell = [&](const std::string& g, const std::string& s, double v) -> const Cell* {
    auto it = cells.find({g, s, v});
    return it == cells.end() ? nullptr : &it->second;
  };
  auto group_named = [&](const std::string& name) -> const Group& {
    for (const Group& g : plan.groups)
      if (g.name == name) return g;
    throw std::logic_error("no group " + name);
  };
  auto reference_of = [&](const Group& g, const std::string& state) {
    return find_cell(g.reference_group.empty() ? g.name : g.reference_group, state, g.reference_for(state));
  };
  // Bias of a cell against its group's reference, relative to the reference mean.
  auto bias_of = [&](const Cell& c, const std::string& obs) {
    const Cell* ref = reference_of(group_named(c.group), c.state);
    if (!ref) return Bias{};
    const CellStat &x = c.stat.at(obs), &r = ref->stat.at(obs);
    const double e2 = (&c == ref ? 0 : x.se_mean * x.se_mean) + r.se_mean * r.se_mean;
    return Bias{(x.mean - r.mean) / r.mean, std::sqrt(&c == ref ? 0 : e2) / std::abs(r.mean)};
  };
  // The truth is Δt = 0.02 at the largest N. Knobs varied around Δt = 0.2 add the Δt = 0.2
  // bias; knobs at N_base add the finite-size bias of N_base (additive, independent knobs).
  auto truth_bias = [&](const Cell& c, const std::string& obs) {
    Bias b = bias_of(c, obs);
    auto add = [&](const Cell* other) {
      if (!other) return;
      const Bias o = bias_of(*other, obs);
      b.rel += o.rel;
      b.rel_err = std::hypot(b.rel_err, o.rel_err);
    };
    const bool stiff = c.group == "stiff_dt", threads = c.group == "threads";
    if (stiff || threads) return b;
    if (c.group != "dt" && c.group != "dt_discrete") add(find_cell("dt", c.state, 0.2));
    if (c.group != "N") add(find_cell("N", c.state, plan.N_base));
    return b;
  };

  AtomicText knobs(dir / "knobs.csv");
  knobs << "group,state,knob,value,obs,n,mean,se_spread,err_run,rel_err_run,rel_sd_run,rel_bias,rel_bias_err,"
           "rel_bias_truth,rel_bias_truth_err,rel_total_truth,chi2,dof,cpu_s,particle_steps,strain_sampled\n";
  AtomicText pareto(dir / "pareto.csv");
  pareto << "state,obs,group,value,cpu_s,particle_steps,rel_total_truth,on_front\n";
  AtomicText md(dir / "tables.md");
  md << "Engine: " << (runs.empty() ? "?" : runs.begin()->second.engine_version) << ", scale " << plan.scale
     << ". Bias in % of the group's reference (± its error: the larger of the reported-bar and the seed-spread "
        "error of the means), err/run = the engine's error bar of one run in % (in brackets the scatter of one run "
        "over seeds, sd), truth = Δt 0.02 at the largest N.\n";
  for (const Group& g : plan.groups) {
    md << "\n#### " << g.name << " (knob " << g.knob << ", reference "
       << (g.reference_group.empty() ? g.name : g.reference_group) << " = " << g.reference_value;
    for (const auto& [state, v] : g.reference_by_state) md << ", " << v << " at " << state;
    md << ")\n\n"
       << "| state | " << g.knob << " | seeds | P* bias % | η* bias % | T* bias % | P* err/run % | η* err/run % | "
          "T* err/run % | P* vs truth % | CPU s/run | wall s/run | particle-steps/run |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& [k, c] : cells) {
      if (c.group != g.name) continue;
      const Cell* ref = reference_of(g, c.state);
      for (const auto& obs : study_observables) {
        const CellStat& s = c.stat.at(obs);
        const Bias b = bias_of(c, obs), t = truth_bias(c, obs);
        const double rel_run = s.err_run / std::abs(s.mean);
        // One run's statistical error is what it scatters by over seeds when that exceeds its bar.
        const double rel_scatter = std::isfinite(s.sd) ? std::max(rel_run, s.sd / std::abs(s.mean)) : rel_run;
        const double total = std::hypot(t.rel, rel_scatter);
        char line[512];
        std::snprintf(line, sizeof line, "%s,%s,%s,%.6g,%s,%d,%.8g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%d,%.4g,%.4g,%.4g\n",
                      g.name.c_str(), c.state.c_str(), g.knob.c_str(), c.value, obs.c_str(), s.n, s.mean, s.se_spread,
                      s.err_run, rel_run, s.sd / std::abs(s.mean), b.rel, b.rel_err, t.rel, t.rel_err, total, s.chi2, s.n - 1, c.cpu_s,
                      c.particle_steps, c.strain_sampled);
        knobs << line;
        if (std::isfinite(total) && g.name != "threads" && g.name != "stiff_dt" && g.name != "adaptive" && g.name != "adaptive_fixed" &&
            g.name != "windows")
          pareto << c.state << ',' << obs << ',' << g.name << ',' << c.value << ',' << c.cpu_s << ','
                 << c.particle_steps << ',' << total << ",0\n";
      }
      auto pct = [](double x) { return 100 * x; };
      std::string row = "| " + c.state + " | ";
      char buf[160];
      std::snprintf(buf, sizeof buf, "%g | %zu |", c.value, c.runs.size());
      row += buf;
      for (const char* obs : {"P_star", "eta_star", "T_star"}) {
        const Bias b = bias_of(c, obs);
        std::snprintf(buf, sizeof buf, " %+.2f ± %.2f |", pct(b.rel), pct(b.rel_err));
        row += buf;
      }
      for (const char* obs : {"P_star", "eta_star", "T_star"}) {
        const CellStat& s = c.stat.at(obs);
        if (std::isfinite(s.sd))
          std::snprintf(buf, sizeof buf, " %.2f (%.2f) |", pct(s.err_run / std::abs(s.mean)), pct(s.sd / std::abs(s.mean)));
        else
          std::snprintf(buf, sizeof buf, " %.2f |", pct(s.err_run / std::abs(s.mean)));
        row += buf;
      }
      const Bias t = truth_bias(c, "P_star");
      std::snprintf(buf, sizeof buf, " %+.2f ± %.2f | %.3g | %.3g | %.3g |", pct(t.rel), pct(t.rel_err), c.cpu_s,
                    c.wall_s, c.particle_steps);
      row += buf;
      (void)ref;
      md << row << '\n';
    }
  }

  // Error-bar validation: over independent seeds, Σχ² / Σdof should be 1 ± √(2/dof).
  AtomicText eb(dir / "errorbars.csv");
  eb << "group,state,obs,chi2,dof,chi2_dof,expected_spread\n";
  md << "\n#### error-bar validation (χ² of the seed means about their mean with the reported bars)\n\n"
        "| group | state | P* χ²/dof | η* χ²/dof | T* χ²/dof | dof | 1 ± √(2/dof) |\n|---|---|---|---|---|---|---|\n";
  std::set<std::string> states_all;
  for (const StatePoint& s : plan.states) states_all.insert(s.name);
  for (const Group& g : plan.groups) {
    std::vector<std::string> rows(states_all.begin(), states_all.end());
    rows.push_back("all");
    for (const std::string& st : rows) {
      std::string line = "| " + g.name + " | " + st + " |";
      int dof_row = 0;
      for (const auto& obs : study_observables) {
        double chi2 = 0;
        int dof = 0;
        for (const auto& [k, c] : cells)
          if (c.group == g.name && (st == "all" || c.state == st) && c.stat.at(obs).n > 1)
            chi2 += c.stat.at(obs).chi2, dof += c.stat.at(obs).n - 1;
        if (dof == 0) continue;
        eb << g.name << ',' << st << ',' << obs << ',' << chi2 << ',' << dof << ',' << chi2 / dof << ','
           << std::sqrt(2.0 / dof) << '\n';
        char buf[64];
        std::snprintf(buf, sizeof buf, " %.2f |", chi2 / dof);
        line += buf;
        dof_row = dof;
      }
      if (dof_row == 0) continue;
      char buf[64];
      std::snprintf(buf, sizeof buf, " %d | 1 ± %.2f |", dof_row, std::sqrt(2.0 / dof_row));
      md << line << buf << '\n';
    }
  }
  // The blocking error needs a sampled strain much longer than the correlation strain: χ²
  // against the sampled strain shows from where on the bar can be trusted.
  md << "\n#### error-bar validation against the sampled strain (group sampling, all states pooled)\n\n"
        "| strain_sample | P* χ²/dof | η* χ²/dof | T* χ²/dof | dof |\n|---|---|---|---|---|\n";
  std::set<double> sample_values;
  for (const auto& [k, c] : cells)
    if (c.group == "sampling") sample_values.insert(c.value);
  for (const double v : sample_values) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "| %g |", v);
    std::string line = buf;
    int dof = 0;
    for (const auto& obs : study_observables) {
      double chi2 = 0;
      dof = 0;
      for (const auto& [k, c] : cells)
        if (c.group == "sampling" && c.value == v && c.stat.at(obs).n > 1)
          chi2 += c.stat.at(obs).chi2, dof += c.stat.at(obs).n - 1;
      std::snprintf(buf, sizeof buf, " %.2f |", dof ? chi2 / dof : NAN);
      line += buf;
    }
    md << line << ' ' << dof << " |\n";
  }
  // One trajectory in consecutive windows: if the windows scatter like independent seeds do, the
  // bar is too small because the series is correlated beyond its blocks, not because of seed memory.
  md << "\n#### one trajectory (seed 1) in consecutive windows (group windows)\n\n"
        "| state | windows | P* window sd % | P* err/run % | T* window sd % | T* err/run % | T* χ²/dof |\n"
        "|---|---|---|---|---|---|---|\n";
  for (const StatePoint& st : plan.states) {
    std::map<std::string, std::vector<Value>> w;
    for (const auto& [k, c] : cells)
      if (c.group == "windows" && c.state == st.name)
        for (const auto& obs : study_observables) w[obs].push_back(c.runs.front()->obs.at(obs));
    if (w["T_star"].size() < 2) continue;
    auto spread = [&](const std::vector<Value>& v, double& mean, double& sd, double& err, double& chi2) {
      mean = sd = err = chi2 = 0;
      for (const Value& x : v) mean += x.mean / v.size(), err += x.err * x.err / v.size();
      for (const Value& x : v) sd += (x.mean - mean) * (x.mean - mean) / (v.size() - 1), chi2 += (x.mean - mean) * (x.mean - mean) / (x.err * x.err) / (v.size() - 1);
      sd = std::sqrt(sd), err = std::sqrt(err);
    };
    double pm, psd, perr, pchi, tm, tsd, terr, tchi;
    spread(w["P_star"], pm, psd, perr, pchi);
    spread(w["T_star"], tm, tsd, terr, tchi);
    char buf[256];
    std::snprintf(buf, sizeof buf, "| %s | %zu | %.2f | %.2f | %.2f | %.2f | %.1f |\n", st.name.c_str(), w["T_star"].size(),
                  100 * psd / pm, 100 * perr / pm, 100 * tsd / tm, 100 * terr / tm, tchi);
    md << buf;
  }
  const std::string points = pareto.str();
  pareto.str(mark_pareto_front(points));

  analyse_adaptive(plan, runs, dir, md);
  knobs.commit();
  eb.commit();
  pareto.commit();
  md.commit();
  std::fprintf(stdout, "wrote %s/{knobs,errorbars,pareto,adaptive,adaptive_seeds}.csv and tables.md (%zu runs)\n", dir.c_str(),
               runs.size());
}

void AtomicText::commit() { campaign::write_file_atomic(path_, str()); }

}  // namespace jamflow::study

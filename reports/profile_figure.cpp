#include "reports/profile_figure.hpp"

#include <fmt/core.h>

#include <filesystem>

#include "reports/campaign_data.hpp"
#include "sim/engine.hpp"

namespace jamflow::reports {

FigureTable build_profile_figure(const campaign::WorkspaceReader& ws, const fits::Table& table,
                                 std::vector<std::string>& notes) {
  FigureTable out;
  for (size_t r = 0; r < table.rows.size(); ++r) {
    const std::string id = cell_text(table, r, "id");
    const auto file = ws.result_file(id);
    if (!std::filesystem::exists(file)) continue;
    sim::ResultData data;
    try {
      data = sim::read_result(file);
    } catch (const std::exception& e) {
      notes.push_back(fmt::format("run {}: {}", id, e.what()));
      continue;
    }
    const auto e = cell_number(table, r, "e");
    const auto phi = cell_number(table, r, "phi");
    const auto tau = cell_number(table, r, "tau_c");
    const auto N = cell_number(table, r, "N");
    auto base_row = [&](const std::string& panel, const std::string& kind,
                        const std::string& series) {
      FigureRow row;
      row.panel = panel;
      row.kind = kind;
      row.series = series;
      row.N = N;
      row.e = e;
      row.tau_c = tau;
      row.phi = phi;
      row.seed = cell_number(table, r, "seed");
      row.run_id = id;
      return row;
    };
    if (data.profile && !data.profile->y.empty()) {
      const auto& p = *data.profile;
      for (size_t i = 0; i < p.y.size() && i < p.u.size(); ++i) {
        auto row = base_row("a", "data", fmt::format("u(y), e={:g}", e.value_or(0)));
        row.x = p.y[i];
        row.y = p.u[i];
        if (i < p.u_err.size()) row.y_err = p.u_err[i];
        out.rows.push_back(row);
      }
      // The uniform shear u = γ̇ y that a profile without a band follows.
      if (auto gd = cell_number(table, r, "gamma_dot"))
        for (double y : {p.y.front(), p.y.back()}) {
          auto row = base_row("a", "theory", "uniform shear gamma_dot*y");
          row.x = y;
          row.y = *gd * y;
          out.rows.push_back(row);
        }
    } else {
      notes.push_back(fmt::format("run {} has no velocity profile", id));
    }
    if (!data.snapshots.empty()) {
      const auto& s = data.snapshots.back();  // the last: the steady state
      const std::string series = fmt::format("snapshot at strain {:.3g}", s.strain);
      for (size_t i = 0; i < s.x.size() && i < s.y.size() && i < s.diameter.size(); ++i) {
        auto row = base_row("b", "particle", series);
        row.x = s.x[i];
        row.y = s.y[i];
        row.size = s.diameter[i];
        out.rows.push_back(row);
      }
    } else {
      notes.push_back(fmt::format("run {} has no snapshot", id));
    }
    return out;  // one run per figure, as in the paper
  }
  notes.push_back("no done run with a result file");
  return out;
}

}  // namespace jamflow::reports

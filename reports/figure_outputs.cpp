#include "reports/figure_outputs.hpp"

#include <fmt/core.h>

namespace jamflow::reports {

std::string FigureOutputs::status() const {
  if (data.name.empty()) return "no runs: its campaign is not in the workspace";
  if (data.done == 0) return fmt::format("no runs done yet (0 of {})", data.planned);
  if (data.partial())
    return fmt::format("partial: {} of {} runs done{}", data.done, data.planned,
                       data.failed ? fmt::format(", {} failed", data.failed) : "");
  return fmt::format("complete: {} runs", data.done);
}

std::string FigureOutputs::fidelity() const {
  if (data.scale == "paper" || data.name.empty()) return "";
  std::string s = fmt::format("Reduced fidelity ({} scale: smaller N, softer tau_c*, shorter "
                              "strains than the paper).", data.scale.empty() ? "custom" : data.scale);
  if (!spec->reduced_note.empty()) s += " " + spec->reduced_note;
  return s;
}

}  // namespace jamflow::reports

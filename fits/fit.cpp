// fit() and plot_data_csv(): dispatch on the model name (DESIGN.md §6).
#include <fmt/format.h>

#include "fits/collapse.hpp"
#include "fits/crossover.hpp"
#include "fits/fits.hpp"
#include "fits/law_models.hpp"

namespace jamflow::fits {
namespace {

constexpr const char* model_list =
    "P_d, eta_d, P_J, eta_J, power_law, collapse, P_J+eta_J, P_d+eta_d, crossover";

void check_window(const FitRequest& r) {
  if (r.window && !(r.window->first < r.window->second))
    throw FitInputError(fmt::format("--window {}:{}: lo must be below hi", r.window->first,
                                    r.window->second));
}

}  // namespace

nlohmann::json fit(const Table& table, const FitRequest& request) {
  check_window(request);
  if (request.model == "collapse") return fit_collapse(table, request);
  if (request.model == "crossover") return fit_crossover(table, request);
  if (auto m = law_model(request.model)) return fit_law(table, request, *m);
  throw FitInputError(fmt::format("unknown model '{}' (models: {})", request.model, model_list));
}

std::string plot_data_csv(const Table& table, const FitRequest& request,
                          const nlohmann::json& fit_result, int samples) {
  if (request.model == "collapse") return collapse_plot_csv(fit_result, samples);
  if (request.model == "crossover") return crossover_plot_csv(table, request, fit_result, samples);
  if (auto m = law_model(request.model)) return law_plot_csv(*m, fit_result, samples);
  throw FitInputError(fmt::format("unknown model '{}' (models: {})", request.model, model_list));
}

}  // namespace jamflow::fits

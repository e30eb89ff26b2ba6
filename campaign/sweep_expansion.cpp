#include "campaign/sweep_expansion.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "campaign/run_identity.hpp"
#include "sim/engine.hpp"

namespace jamflow::campaign {

namespace {

// A sweep with more points than this is a typo (a step of 1e-9), not a campaign.
constexpr std::size_t max_points = 10'000'000;

std::string reason_of(const sim::ParameterError& e) {
  // ParameterError::what() is "key = value: reason"; the problem line names key and value itself.
  const std::string what = e.what();
  const std::string prefix = e.key + " = " + e.value + ": ";
  return what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;
}

}  // namespace

std::vector<double> range_values(double start, double stop, double step) {
  std::vector<double> out;
  if (step == 0 || !std::isfinite(start) || !std::isfinite(stop) || !std::isfinite(step)) return out;
  const double ratio = (stop - start) / step;
  if (ratio < -1e-9) return out;
  // Computing start + i·step for each i (never accumulating) keeps the error of one value at
  // one rounding; the 1e-9 tolerance includes a stop that is a whole number of steps away.
  const auto n = static_cast<std::size_t>(std::floor(ratio + 1e-9));
  if (n >= max_points) return out;
  for (std::size_t i = 0; i <= n; ++i) out.push_back(round12(start + static_cast<double>(i) * step));
  return out;
}

std::vector<double> logrange_values(double start, double stop, int num) {
  std::vector<double> out;
  if (num < 1 || start <= 0 || stop <= 0) return out;
  if (num == 1) return {round12(start)};
  const double a = std::log(start), b = std::log(stop);
  for (int i = 0; i < num; ++i) {
    const double v = i == 0 ? start : i == num - 1 ? stop : std::exp(a + (b - a) * i / (num - 1));
    out.push_back(round12(v));
  }
  return out;
}

bool check_parameter_key(const std::string& key, const nlohmann::json& value, const std::string& pointer,
                         ProblemList& problems) {
  const auto& keys = sim::parameter_keys();
  if (key != "predecessor" && std::find(keys.begin(), keys.end(), key) != keys.end()) return true;
  if (key == "predecessor") {
    problems.add(pointer, value, "\"predecessor\" is set by the continuation protocol, not by hand");
    return false;
  }
  std::vector<std::string> candidates;
  for (const auto& k : keys)
    if (k != "predecessor") candidates.push_back(k);
  problems.unknown_key(pointer, key, value, candidates);
  return false;
}

bool check_parameter(const std::string& key, const nlohmann::json& value, const std::string& pointer,
                     ProblemList& problems) {
  // One key on its own: type and range. The other keys are set where the engine's checks that
  // involve several keys (dt < t_c/5, box larger than the contact range) cannot fire, so those
  // are reported once, for the resolved run, instead of wrongly against a lone value.
  static const sim::Parameters permissive = [] {
    sim::Parameters p;
    p.e = 1e-3;
    p.phi = 0.01;
    p.dt = 1e-4;
    p.target_rel_error = 0;
    return p;
  }();
  try {
    (void)sim::parameters_from_json(nlohmann::json{{key, value}}, permissive);
    return true;
  } catch (const sim::ParameterError& e) {
    problems.add(pointer, value, reason_of(e));
  } catch (const std::exception& e) {
    problems.add(pointer, value, e.what());
  }
  return false;
}

namespace {

std::vector<nlohmann::json> expand_axis(const std::string& key, const nlohmann::json& spec,
                                        const std::string& ptr, ProblemList& problems) {
  std::vector<nlohmann::json> values;
  if (spec.is_array()) {
    if (spec.empty()) problems.add(ptr, spec, "an axis needs at least one value");
    for (const auto& v : spec) values.push_back(round_numbers(v));
  } else if (spec.is_object() && spec.size() == 1 && (spec.contains("range") || spec.contains("logrange"))) {
    const bool log = spec.contains("logrange");
    const std::string kind = log ? "logrange" : "range";
    const auto& r = spec[kind];
    const std::string rptr = ptr + "/" + kind;
    const std::vector<std::string> fields = log ? std::vector<std::string>{"start", "stop", "num"}
                                                : std::vector<std::string>{"start", "stop", "step"};
    if (!r.is_object()) {
      problems.add(rptr, r, fmt::format("a {} is an object {{{}}}", kind, fmt::join(fields, ", ")));
      return {};
    }
    bool ok = true;
    for (const auto& [k, v] : r.items())
      if (std::find(fields.begin(), fields.end(), k) == fields.end()) {
        problems.unknown_key(rptr + "/" + pointer_token(k), k, v, fields);
        ok = false;
      }
    for (const auto& f : fields) {
      if (!r.contains(f)) {
        problems.add(rptr, r, fmt::format("missing \"{}\"", f));
        ok = false;
      } else if (!r[f].is_number() || (f == "num" && !r[f].is_number_integer())) {
        problems.add(rptr + "/" + f, r[f], f == "num" ? "must be an integer" : "must be a number");
        ok = false;
      }
    }
    if (!ok) return {};
    std::vector<double> vs;
    if (log) {
      const double start = r["start"].get<double>(), stop = r["stop"].get<double>();
      const auto num = r["num"].get<long long>();
      if (start <= 0 || stop <= 0) {
        problems.add(rptr, r, "a logrange needs start > 0 and stop > 0");
        return {};
      }
      if (num < 1 || num > static_cast<long long>(max_points)) {
        problems.add(rptr + "/num", r["num"], "must be at least 1");
        return {};
      }
      vs = logrange_values(start, stop, static_cast<int>(num));
    } else {
      const double start = r["start"].get<double>(), stop = r["stop"].get<double>(), step = r["step"].get<double>();
      if (step == 0) {
        problems.add(rptr + "/step", r["step"], "must not be zero");
        return {};
      }
      vs = range_values(start, stop, step);
      if (vs.empty()) {
        problems.add(rptr, r, "the range is empty: step points away from stop (or has too many points)");
        return {};
      }
    }
    // A range over an integer parameter (N, seed ...) must produce integers.
    const bool integral = std::all_of(vs.begin(), vs.end(), [](double v) { return v == std::floor(v); }) &&
                          !r["start"].is_number_float() && (log || !r["step"].is_number_float());
    for (double v : vs) values.push_back(integral ? nlohmann::json(static_cast<long long>(v)) : nlohmann::json(v));
  } else {
    problems.add(ptr, spec,
                 "an axis value is a list, {\"range\": {start, stop, step}} or {\"logrange\": {start, stop, num}}");
    return {};
  }
  bool ok = true;
  for (std::size_t i = 0; i < values.size(); ++i)
    ok = check_parameter(key, values[i], spec.is_array() ? fmt::format("{}/{}", ptr, i) : ptr, problems) && ok;
  return ok ? values : std::vector<nlohmann::json>{};
}

}  // namespace

std::vector<nlohmann::json> expand_sweep(const nlohmann::json& node, const std::string& pointer,
                                         ProblemList& problems, std::vector<std::string>& axes) {
  if (!node.is_object()) {
    problems.add(pointer, node, "a sweep node is an object {\"product\": [...]} or {\"zip\": [...]}");
    return {};
  }
  const bool is_product = node.contains("product"), is_zip = node.contains("zip");
  if (node.size() == 1 && (is_product || is_zip)) {
    const std::string kind = is_product ? "product" : "zip";
    const auto& items = node[kind];
    const std::string ptr = pointer + "/" + kind;
    if (!items.is_array() || items.empty()) {
      problems.add(ptr, items, fmt::format("\"{}\" takes a non-empty list of axes or sweep nodes", kind));
      return {};
    }
    std::vector<std::vector<nlohmann::json>> parts;
    bool ok = true;
    for (std::size_t i = 0; i < items.size(); ++i) {
      auto part = expand_sweep(items[i], fmt::format("{}/{}", ptr, i), problems, axes);
      ok = ok && !part.empty();
      parts.push_back(std::move(part));
    }
    if (!ok) return {};
    std::vector<nlohmann::json> out;
    if (is_zip) {
      for (std::size_t i = 1; i < parts.size(); ++i)
        if (parts[i].size() != parts[0].size()) {
          problems.add(fmt::format("{}/{}", ptr, i), items[i],
                       fmt::format("zip items need equal lengths: this one has {} values, item 0 has {}",
                                   parts[i].size(), parts[0].size()));
          ok = false;
        }
      if (!ok) return {};
      for (std::size_t j = 0; j < parts[0].size(); ++j) {
        nlohmann::json point = nlohmann::json::object();
        for (const auto& part : parts) point.update(part[j]);
        out.push_back(std::move(point));
      }
      return out;
    }
    std::size_t total = 1;
    for (const auto& part : parts) total *= part.size();
    if (total > max_points) {
      problems.add(ptr, nlohmann::json(total), "the product has too many points");
      return {};
    }
    out.push_back(nlohmann::json::object());
    for (const auto& part : parts) {
      std::vector<nlohmann::json> next;
      next.reserve(out.size() * part.size());
      for (const auto& head : out)
        for (const auto& p : part) {
          nlohmann::json point = head;
          point.update(p);
          next.push_back(std::move(point));
        }
      out = std::move(next);
    }
    return out;
  }
  if (node.size() == 1 && !node.begin().value().is_null()) {
    // An axis: one parameter key.
    const std::string key = node.begin().key();
    const std::string ptr = pointer + "/" + pointer_token(key);
    if (!check_parameter_key(key, node.begin().value(), ptr, problems)) return {};
    if (std::find(axes.begin(), axes.end(), key) != axes.end()) {
      problems.add(ptr, node.begin().value(), fmt::format("\"{}\" is swept by two axes", key));
      return {};
    }
    axes.push_back(key);
    std::vector<nlohmann::json> out;
    for (auto& v : expand_axis(key, node.begin().value(), ptr, problems)) out.push_back({{key, v}});
    return out;
  }
  problems.add(pointer, node,
               "a sweep item is {\"product\": [...]}, {\"zip\": [...]} or an axis with exactly one parameter key");
  return {};
}

}  // namespace jamflow::campaign

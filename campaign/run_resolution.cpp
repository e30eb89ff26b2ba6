#include "campaign/run_resolution.hpp"

#include <algorithm>
#include <map>
#include <set>

#include <fmt/format.h>

#include "campaign/run_identity.hpp"
#include "campaign/sweep_expansion.hpp"
#include "sim/engine.hpp"

namespace jamflow::campaign {

nlohmann::json resolve_parameters(const nlohmann::json& raw) {
  return sim::parameters_to_json(sim::parameters_from_json(raw));
}

namespace {

bool equal_value(const nlohmann::json& a, const nlohmann::json& b) {
  if (a.is_number() && b.is_number()) return round12(a.get<double>()) == round12(b.get<double>());
  return a == b;
}

bool is_range(const nlohmann::json& v) {
  return v.is_object() && !v.empty() &&
         std::all_of(v.items().begin(), v.items().end(), [](const auto& kv) {
           return (kv.key() == "min" || kv.key() == "max") && kv.value().is_number();
         });
}

void check_base(const nlohmann::json& base, ProblemList& pl) {
  if (!base.is_object()) {
    pl.add("/base", base, "\"base\" is an object of parameters");
    return;
  }
  for (const auto& [k, v] : base.items()) {
    const std::string ptr = "/base/" + pointer_token(k);
    if (check_parameter_key(k, v, ptr, pl)) check_parameter(k, round_numbers(v), ptr, pl);
  }
}

/// Seeds of `replicas`, or an empty list when there is none (the base's seed then applies).
std::vector<long long> replica_seeds(const nlohmann::json& c, ProblemList& pl) {
  if (!c.contains("replicas")) return {};
  const auto& r = c["replicas"];
  if (r.is_number_integer()) {
    if (r.get<long long>() < 1) {
      pl.add("/replicas", r, "the number of replicas must be at least 1");
      return {};
    }
    long long first = 1;
    if (c.contains("base") && c["base"].is_object() && c["base"].contains("seed") &&
        c["base"]["seed"].is_number_integer())
      first = c["base"]["seed"].get<long long>();
    std::vector<long long> seeds;
    for (long long i = 0; i < r.get<long long>(); ++i) seeds.push_back(first + i);
    return seeds;
  }
  if (r.is_array() && !r.empty()) {
    std::vector<long long> seeds;
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (!r[i].is_number_integer() || r[i].get<long long>() < 0) {
        pl.add(fmt::format("/replicas/{}", i), r[i], "a seed is a non-negative integer");
        continue;
      }
      if (std::find(seeds.begin(), seeds.end(), r[i].get<long long>()) != seeds.end())
        pl.add(fmt::format("/replicas/{}", i), r[i], "this seed is listed twice");
      seeds.push_back(r[i].get<long long>());
    }
    return seeds;
  }
  pl.add("/replicas", r, "\"replicas\" is an integer n >= 1 or a list of seeds");
  return {};
}

void check_overrides(const nlohmann::json& ov, ProblemList& pl) {
  if (!ov.is_array()) {
    pl.add("/overrides", ov, "\"overrides\" is a list of {\"where\": {...}, \"set\": {...}}");
    return;
  }
  for (std::size_t i = 0; i < ov.size(); ++i) {
    const std::string ptr = fmt::format("/overrides/{}", i);
    const auto& o = ov[i];
    if (!o.is_object()) {
      pl.add(ptr, o, "an override is {\"where\": {...}, \"set\": {...}}");
      continue;
    }
    for (const auto& [k, v] : o.items())
      if (k != "where" && k != "set") pl.unknown_key(ptr + "/" + pointer_token(k), k, v, {"where", "set"});
    for (const char* part : {"where", "set"}) {
      if (!o.contains(part) || !o[part].is_object()) {
        pl.add(ptr + "/" + part, o.contains(part) ? o[part] : nlohmann::json(),
               fmt::format("\"{}\" must be an object of parameters", part));
        continue;
      }
      for (const auto& [k, v] : o[part].items()) {
        const std::string kptr = ptr + "/" + part + "/" + pointer_token(k);
        if (!check_parameter_key(k, v, kptr, pl)) continue;
        if (std::string(part) == "where" && v.is_object()) {
          if (!is_range(v)) pl.add(kptr, v, "a range match is {\"min\": a, \"max\": b} (either side optional)");
        } else {
          check_parameter(k, round_numbers(v), kptr, pl);
        }
      }
    }
  }
}

}  // namespace

bool matches_where(const nlohmann::json& resolved, const nlohmann::json& where) {
  for (const auto& [k, cond] : where.items()) {
    if (!resolved.contains(k)) return false;
    const auto& v = resolved[k];
    if (is_range(cond)) {
      if (!v.is_number()) return false;
      const double x = round12(v.get<double>());
      if (cond.contains("min") && x < round12(cond["min"].get<double>())) return false;
      if (cond.contains("max") && x > round12(cond["max"].get<double>())) return false;
    } else if (!equal_value(v, cond)) {
      return false;
    }
  }
  return true;
}

std::vector<RunSpec> resolve_runs(const nlohmann::json& c, ProblemList& pl) {
  const std::size_t before = pl.problems().size();
  nlohmann::json base = nlohmann::json::object();
  if (c.contains("base")) {
    check_base(c["base"], pl);
    if (c["base"].is_object()) base = round_numbers(c["base"]);
  }
  std::vector<std::string> axes;
  std::vector<nlohmann::json> points = {nlohmann::json::object()};
  if (c.contains("sweep")) points = expand_sweep(c["sweep"], "/sweep", pl, axes);
  const std::vector<long long> seeds = replica_seeds(c, pl);
  if (!seeds.empty() && std::find(axes.begin(), axes.end(), "seed") != axes.end())
    pl.add("/replicas", c["replicas"], "\"seed\" is also a sweep axis: use one or the other");
  nlohmann::json overrides = nlohmann::json::array();
  if (c.contains("overrides")) {
    check_overrides(c["overrides"], pl);
    if (c["overrides"].is_array()) overrides = round_numbers(c["overrides"]);
  }
  const std::string protocol = c.contains("protocol") && c["protocol"].is_string() ? c["protocol"].get<std::string>() : "independent";
  if (c.contains("protocol") && (!c["protocol"].is_string() || (protocol != "independent" && protocol != "continuation")))
    pl.add("/protocol", c["protocol"], "must be \"independent\" or \"continuation\"");
  std::string axis = "phi";
  if (c.contains("continuation_axis")) {
    if (!c["continuation_axis"].is_string())
      pl.add("/continuation_axis", c["continuation_axis"], "must be a parameter key");
    else
      axis = c["continuation_axis"].get<std::string>();
  }
  const bool continuation = protocol == "continuation";
  if (continuation && std::find(axes.begin(), axes.end(), axis) == axes.end())
    pl.add(c.contains("continuation_axis") ? "/continuation_axis" : "/protocol",
           c.contains("continuation_axis") ? c["continuation_axis"] : c["protocol"],
           fmt::format("the continuation axis \"{}\" is not swept", axis));
  if (pl.problems().size() != before) return {};

  std::vector<RunSpec> runs;
  std::set<std::string> seen_messages;  // one problem per distinct reason, not one per run
  std::map<std::string, std::string> chain_last;  // chain key -> id of its latest run
  std::set<std::string> ids;
  const std::vector<long long> seed_list = seeds.empty() ? std::vector<long long>{-1} : seeds;
  for (const auto& point : points) {
    for (long long seed : seed_list) {
      nlohmann::json raw = base;
      raw.update(point);
      if (seed >= 0) raw["seed"] = seed;
      nlohmann::json resolved;
      try {
        resolved = resolve_parameters(raw);
        for (std::size_t i = 0; i < overrides.size(); ++i) {
          if (!matches_where(resolved, overrides[i]["where"])) continue;
          nlohmann::json changed = resolved;
          changed.update(overrides[i]["set"]);
          resolved = resolve_parameters(changed);
        }
      } catch (const sim::ParameterError& e) {
        // Point at the key the engine refused where the campaign sets it.
        const bool swept = point.contains(e.key);
        const std::string ptr = !swept && base.contains(e.key) ? "/base/" + pointer_token(e.key)
                                : c.contains("sweep")          ? std::string("/sweep")
                                                               : std::string("/base");
        if (seen_messages.insert(e.what()).second)
          pl.add(ptr, ptr.rfind("/base/", 0) == 0 ? base[e.key] : raw, fmt::format("{} (in run {})", e.what(), raw.dump()));
        continue;
      }
      // A continuation chain is every run sharing the sweep point's other coordinates (and
      // seed), in the order the axis lists its values; overrides do not split chains.
      std::string chain;
      if (continuation) {
        nlohmann::json key = point;
        key.erase(axis);
        if (seed >= 0) key["seed"] = seed;
        chain = canonical_json(key);
        if (auto it = chain_last.find(chain); it != chain_last.end()) {
          nlohmann::json with = resolved;
          with["predecessor"] = it->second;
          try {
            resolved = resolve_parameters(with);
          } catch (const sim::ParameterError&) {
            resolved = with;  // an engine that does not echo predecessor: keep it in the identity
          }
          if (!resolved.contains("predecessor")) resolved["predecessor"] = it->second;
        }
      }
      RunSpec spec{run_id(resolved), resolved};
      if (continuation) chain_last[chain] = spec.id;
      if (ids.insert(spec.id).second) runs.push_back(std::move(spec));
    }
  }
  return runs;
}

}  // namespace jamflow::campaign

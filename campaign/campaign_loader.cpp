// load_campaigns: reads a campaign file (following `include`s), validates every key of the
// schema (docs/campaign-schema.md) and expands it into fully resolved runs. All problems of
// all files are collected and thrown together as one InputError.
#include <algorithm>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "campaign/campaign.hpp"
#include "campaign/problems.hpp"
#include "campaign/run_identity.hpp"
#include "campaign/run_resolution.hpp"
#include "campaign/sweep_expansion.hpp"
#include "sim/engine.hpp"

namespace jamflow::campaign {

namespace {

namespace fs = std::filesystem;

const std::vector<std::string> top_keys = {"name", "description", "include", "base", "sweep", "replicas",
                                           "overrides", "protocol", "continuation_axis", "run"};
const std::vector<std::string> run_keys = {"checkpoint_interval_s", "slurm"};
const std::vector<std::string> slurm_keys = {"partition", "time", "account", "array_throttle", "bundle", "extra"};

bool is_parameter_key(const std::string& k) {
  const auto& keys = sim::parameter_keys();
  return std::find(keys.begin(), keys.end(), k) != keys.end();
}

void check_run_block(const nlohmann::json& run, ProblemList& pl) {
  if (!run.is_object()) {
    pl.add("/run", run, "\"run\" is an object of execution controls");
    return;
  }
  for (const auto& [k, v] : run.items()) {
    const std::string ptr = "/run/" + pointer_token(k);
    if (k == "checkpoint_interval_s") {
      if (!v.is_number() || v.get<double>() <= 0) pl.add(ptr, v, "must be a positive number of seconds");
    } else if (k == "slurm") {
      if (!v.is_object()) {
        pl.add(ptr, v, "\"slurm\" is an object");
        continue;
      }
      for (const auto& [sk, sv] : v.items()) {
        const std::string sptr = ptr + "/" + pointer_token(sk);
        if (sk == "partition" || sk == "time" || sk == "account") {
          if (!sv.is_string() || sv.get<std::string>().empty()) pl.add(sptr, sv, "must be a non-empty string");
        } else if (sk == "array_throttle" || sk == "bundle") {
          if (!sv.is_number_integer() || sv.get<long long>() < 1) pl.add(sptr, sv, "must be an integer >= 1");
        } else if (sk == "extra") {
          if (!sv.is_array() || !std::all_of(sv.begin(), sv.end(), [](const auto& x) { return x.is_string(); }))
            pl.add(sptr, sv, "must be a list of sbatch option strings");
        } else {
          pl.unknown_key(sptr, sk, sv, slurm_keys);
        }
      }
    } else {
      pl.unknown_key(ptr, k, v, run_keys,
                     is_parameter_key(k) ? "parameters change results and belong in \"base\"" : "");
    }
  }
}

struct Loader {
  std::vector<Problem> problems;
  std::vector<Campaign> campaigns;
  std::vector<fs::path> stack;  // include chain, to report cycles

  void load(const fs::path& file, const std::string& included_from) {
    const fs::path canon = fs::weakly_canonical(file);
    ProblemList pl(file.string());
    if (std::find(stack.begin(), stack.end(), canon) != stack.end()) {
      pl.add("/include", nlohmann::json(file.string()), "include cycle: this file includes itself");
      return flush(pl);
    }
    std::ifstream in(file);
    if (!in) {
      pl.add("/", nlohmann::json(), included_from.empty() ? std::string("cannot read the file")
                                                          : fmt::format("cannot read the file (included from {})", included_from));
      return flush(pl);
    }
    std::stringstream text;
    text << in.rdbuf();
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text.str());
    } catch (const nlohmann::json::parse_error& e) {
      pl.add("/", nlohmann::json(), fmt::format("not valid JSON: {}", e.what()));
      return flush(pl);
    }
    stack.push_back(canon);
    load_json(j, file, pl);
    stack.pop_back();
  }

  void flush(ProblemList& pl) {
    for (auto& p : pl.problems()) problems.push_back(std::move(p));
    pl.problems().clear();
  }

  void load_json(const nlohmann::json& j, const fs::path& file, ProblemList& pl) {
    if (!j.is_object()) {
      pl.add("/", j, "a campaign is a JSON object");
      return flush(pl);
    }
    for (const auto& [k, v] : j.items())
      if (std::find(top_keys.begin(), top_keys.end(), k) == top_keys.end())
        pl.unknown_key(fmt::format("/{}", pointer_token(k)), k, v, top_keys,
                       is_parameter_key(k) ? "parameters belong in \"base\" or a sweep axis" : "");
    const bool has_include = j.contains("include");
    std::string name;
    if (j.contains("name")) {
      static const std::regex name_re("[A-Za-z0-9_.+-]+");
      if (!j["name"].is_string() || !std::regex_match(j["name"].get<std::string>(), name_re))
        pl.add("/name", j["name"], "a name is a string of letters, digits and _ . + -");
      else
        name = j["name"].get<std::string>();
    } else if (!has_include) {
      pl.add("/", nlohmann::json(), "missing \"name\"");
    }
    if (j.contains("description") && !j["description"].is_string())
      pl.add("/description", j["description"], "must be a string");
    if (j.contains("run")) check_run_block(j["run"], pl);

    if (has_include) {
      for (const char* own : {"base", "sweep", "replicas", "overrides", "protocol", "continuation_axis"})
        if (j.contains(own))
          pl.add(fmt::format("/{}", own), j[own], "a file with \"include\" has no runs of its own");
      const auto& inc = j["include"];
      if (!inc.is_array() || inc.empty() ||
          !std::all_of(inc.begin(), inc.end(), [](const auto& x) { return x.is_string(); })) {
        pl.add("/include", inc, "\"include\" is a non-empty list of campaign file paths");
        return flush(pl);
      }
      flush(pl);
      for (std::size_t i = 0; i < inc.size(); ++i) {
        const fs::path sub = file.parent_path() / inc[i].get<std::string>();
        if (!fs::exists(sub)) {
          ProblemList missing(file.string());
          missing.add(fmt::format("/include/{}", i), inc[i], "no such file: " + sub.string());
          flush(missing);
          continue;
        }
        load(sub, file.string());
      }
      return;
    }

    Campaign c;
    c.name = name;
    if (j.contains("description") && j["description"].is_string()) c.description = j["description"].get<std::string>();
    c.file = file;
    c.source = j;
    c.run_controls = j.contains("run") && j["run"].is_object() ? j["run"] : nlohmann::json::object();
    if (!c.run_controls.contains("checkpoint_interval_s")) c.run_controls["checkpoint_interval_s"] = 300;
    const std::size_t before = pl.problems().size();
    c.runs = resolve_runs(j, pl);
    if (pl.problems().size() == before) {
      for (const auto& other : campaigns)
        if (other.name == c.name)
          pl.add("/name", j["name"], fmt::format("two campaigns are named \"{}\" (the other in {})", c.name, other.file.string()));
      campaigns.push_back(std::move(c));
    }
    flush(pl);
  }
};

}  // namespace

std::vector<Campaign> load_campaigns(const std::filesystem::path& file) {
  Loader loader;
  loader.load(file, "");
  if (!loader.problems.empty()) throw InputError(std::move(loader.problems));
  return std::move(loader.campaigns);
}

}  // namespace jamflow::campaign

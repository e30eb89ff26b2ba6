#include "campaign/slurm_queue.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <sstream>

#include <fmt/format.h>

#include "campaign/atomic_file.hpp"
#include "campaign/run_lock.hpp"
#include "campaign/workspace_layout.hpp"

namespace jamflow::campaign {

namespace fs = std::filesystem;

std::vector<SubmittedJob> read_submitted_jobs(const fs::path& ws) {
  std::vector<SubmittedJob> out;
  auto text = read_file(layout::slurm_jobs(ws));
  if (!text) return out;
  auto j = nlohmann::json::parse(*text, nullptr, false);
  if (!j.is_object() || !j.contains("jobs") || !j["jobs"].is_array()) return out;
  for (const auto& x : j["jobs"]) {
    try {
      SubmittedJob s;
      s.job_id = x.at("job_id").get<std::string>();
      s.dir = x.at("dir").get<std::string>();
      s.tasks = x.at("tasks").get<std::vector<std::vector<std::string>>>();
      s.submitted = x.value("submitted", 0.0);
      out.push_back(std::move(s));
    } catch (const nlohmann::json::exception&) {
    }
  }
  return out;
}

void append_submitted_job(const fs::path& ws, const SubmittedJob& job) {
  fs::create_directories(layout::slurm_dir(ws));
  // Two `jamflow run --executor slurm` must not drop each other's job: serialise the update.
  std::optional<RunLock> lock;
  for (int i = 0; i < 200 && !lock; ++i) {
    if (auto l = RunLock::try_acquire(layout::slurm_dir(ws) / "jobs.lock")) lock.emplace(std::move(*l));
    else ::usleep(50'000);
  }
  nlohmann::json all = {{"jobs", nlohmann::json::array()}};
  if (auto text = read_file(layout::slurm_jobs(ws))) {
    auto j = nlohmann::json::parse(*text, nullptr, false);
    if (j.is_object() && j.contains("jobs") && j["jobs"].is_array()) all = j;
  }
  all["jobs"].push_back(
      {{"job_id", job.job_id}, {"dir", job.dir.string()}, {"tasks", job.tasks}, {"submitted", job.submitted}});
  write_file_atomic(layout::slurm_jobs(ws), all.dump(1) + "\n");
}

ShellResult shell(const std::string& command) {
  ShellResult r;
  FILE* p = ::popen(command.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

bool is_active_state(const std::string& s) {
  return s == "PENDING" || s == "RUNNING" || s == "CONFIGURING" || s == "COMPLETING" || s == "SUSPENDED" ||
         s == "REQUEUED" || s == "RESIZING" || s == "STAGE_OUT" || s == "SIGNALING" || s == "REQUEUE_HOLD" ||
         s == "REQUEUE_FED";
}

namespace {
/// "12_[0-3,5%2]" -> 12_0 ... 12_3, 12_5 (a pending array squeue prints as one line).
std::vector<std::string> expand_task_ids(const std::string& id) {
  const auto us = id.find('_');
  if (us == std::string::npos || id.size() <= us + 1 || id[us + 1] != '[') return {id};
  const std::string job = id.substr(0, us);
  std::string inner = id.substr(us + 2);
  inner = inner.substr(0, inner.find_first_of("]%"));
  std::vector<std::string> out;
  std::istringstream parts(inner);
  for (std::string part; std::getline(parts, part, ',');) {
    const auto dash = part.find('-');
    try {
      const long a = std::stol(part.substr(0, dash));
      const long b = dash == std::string::npos ? a : std::stol(part.substr(dash + 1));
      for (long t = a; t <= b && t - a < 1'000'000; ++t) out.push_back(fmt::format("{}_{}", job, t));
    } catch (const std::exception&) {
    }
  }
  return out;
}
}  // namespace

std::optional<std::map<std::string, std::string>> squeue_states(const std::vector<std::string>& job_ids) {
  if (job_ids.empty()) return std::map<std::string, std::string>{};
  std::string list;
  for (const auto& j : job_ids) list += (list.empty() ? "" : ",") + j;
  // -r prints every array task on its own line; timeout: a missing controller must not hang status.
  const ShellResult r = shell(fmt::format("timeout 20 squeue -h -r -t all -o '%i %T' -j {} 2>/dev/null", list));
  if (r.status != 0) return std::nullopt;
  std::map<std::string, std::string> out;
  std::istringstream in(r.out);
  for (std::string id, state; in >> id >> state;)
    for (const auto& t : expand_task_ids(id)) out[t] = state;
  return out;
}

std::map<std::string, std::string> run_scheduler_states(const std::vector<SubmittedJob>& jobs,
                                                        const std::map<std::string, std::string>& states) {
  std::map<std::string, std::string> out;
  for (const auto& j : jobs)  // in submission order: a later job's task overrides an earlier one
    for (std::size_t t = 0; t < j.tasks.size(); ++t) {
      const std::string task = fmt::format("{}_{}", j.job_id, t);
      const auto it = states.find(task);
      if (it == states.end()) continue;
      for (const auto& id : j.tasks[t]) out[id] = task + " " + it->second;
    }
  return out;
}

}  // namespace jamflow::campaign

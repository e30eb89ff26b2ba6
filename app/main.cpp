// The `jamflow` command: parses the command line (CLI11) and dispatches to one cmd_* function
// per subcommand. Nothing else lives here.

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <cstdio>

#include "commands.hpp"
#include "jamflow/version.hpp"

namespace {

std::string version_string() {
  return fmt::format("jamflow {} (commit {}, {} build)", jamflow::version, jamflow::git_commit,
                     jamflow::build_type);
}

bool has_subcommand(const CLI::App& app, const std::string& name) {
  for (const auto* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    if (sub->get_name() == name) return true;
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace jamflow::app;
  CLI::App app{
      "jamflow: campaigns of sheared 2D granular-disk simulations (Otsuki, Hayakawa, Luding "
      "2010)\nexpand a JSON campaign into runs, run them locally or on SLURM, fit, report.",
      "jamflow"};
  app.set_version_flag("--version", version_string());
  app.require_subcommand(1);
  app.fallthrough(false);

  SimOptions sim;
  auto* sim_cmd = app.add_subcommand("sim", "One run in the foreground; prints its summary JSON");
  sim_cmd->add_option("params", sim.params_file, "PARAMS.json with parameter keys (optional)")
      ->check(CLI::ExistingFile);
  sim_cmd->add_option("--set", sim.sets, "Override one parameter, key=value (repeatable)");
  sim_cmd->add_option("--out", sim.out_dir,
                      "Directory for result.h5 and checkpoints (default: write nothing)");

  RunOptions run;
  auto* run_cmd = app.add_subcommand("run", "Expand and run a campaign (resumes what is unfinished)");
  run_cmd->add_option("campaign", run.campaign_file, "CAMPAIGN.json")->required();
  run_cmd->add_option("--workspace", run.workspace, "Workspace directory")->capture_default_str();
  run_cmd->add_option("--jobs,-j", run.jobs, "Runs in parallel")->capture_default_str()
      ->check(CLI::PositiveNumber);
  run_cmd->add_option("--executor", run.executor, "Where runs execute")->capture_default_str()
      ->check(CLI::IsMember({"local", "slurm"}));
  run_cmd->add_flag("--retry-failed", run.retry_failed, "Rerun runs that failed");
  run_cmd->add_option("--slurm-opt", run.slurm_opts, "Extra sbatch option line (repeatable)");
  run_cmd->add_flag("--rerun-stale", run.rerun_stale, "Recompute runs made by another engine version");
  run_cmd->add_flag("--no-wait", run.no_wait, "slurm: submit the array and return without waiting");

  // Hidden: what `run` starts per run and what SLURM array tasks execute.
  WorkerOptions worker;
  auto* worker_cmd = app.add_subcommand("worker", "Internal: execute runs of a workspace");
  worker_cmd->group("");
  worker_cmd->add_option("runs", worker.run_ids, "Run ids");
  worker_cmd->add_option("--workspace", worker.workspace, "Workspace directory")->capture_default_str();
  worker_cmd->add_option("--task-list", worker.task_list, "File with one line of run ids per array task");
  worker_cmd->add_option("--task-index", worker.task_index, "Line of --task-list to execute");
  worker_cmd->add_option("--checkpoint-interval", worker.checkpoint_interval_s, "Wall seconds between checkpoints");
  worker_cmd->add_flag("--retry-failed", worker.retry_failed, "Rerun failed runs");
  worker_cmd->add_flag("--rerun-stale", worker.rerun_stale, "Rerun stale runs");

  PlanOptions plan;
  auto* plan_cmd = app.add_subcommand("plan", "Dry run: runs to create, runs present, estimated cost");
  plan_cmd->add_option("campaign", plan.campaign_file, "CAMPAIGN.json")->required();
  plan_cmd->add_option("--workspace", plan.workspace, "Workspace directory")->capture_default_str();

  StatusOptions status;
  auto* status_cmd = app.add_subcommand("status", "Counts of runs by state and a table of runs");
  status_cmd->add_option("--workspace", status.workspace, "Workspace directory")->capture_default_str();
  status_cmd->add_flag("--json", status.json, "Machine-readable output");

  TableOptions table;
  auto* table_cmd = app.add_subcommand("table", "Tidy CSV of done runs on stdout");
  table_cmd->add_option("--workspace", table.workspace, "Workspace directory")->capture_default_str();
  table_cmd->add_option("--campaign", table.campaign, "Only runs of this campaign");
  table_cmd->add_flag("--by-point", table.by_point,
                      "One row per state point, its seeds combined (mean, error max(bars, seed spread), chi2/dof)");

  FitOptions fit;
  auto* fit_cmd = app.add_subcommand("fit", "Fit a model to a table (GSL nonlinear least squares)");
  fit_cmd->add_option("table", fit.table_file, "TABLE.csv")->required()->check(CLI::ExistingFile);
  fit_cmd->add_option("--model", fit.model,
                      "P_d, eta_d, P_J, eta_J, power_law, collapse, P_J+eta_J, P_d+eta_d, crossover")
      ->required();
  fit_cmd->add_option("--where", fit.where, "Keep rows with col=value (repeatable)");
  fit_cmd->add_option("--x", fit.x, "x column")->capture_default_str();
  fit_cmd->add_option("--y", fit.y, "y column (default from the model)");
  fit_cmd->add_option("--err", fit.err, "error column (default <y>_err)");
  fit_cmd->add_option("--window", fit.window, "Fit window lo:hi in x (default: automatic)");
  fit_cmd->add_option("--fix", fit.fix, "Fix a parameter, k=v (repeatable)");
  fit_cmd->add_option("--tau-col", fit.tau_col, "τ_c* column for collapse")->capture_default_str();
  fit_cmd->add_flag("--free-exponents", fit.free_exponents, "collapse: fit the exponents too");
  fit_cmd->add_option("--plot-data", fit.plot_data, "Write the fitted curve (CSV) here");
  fit_cmd->add_option("--out", fit.out, "Write the fit JSON here");

  ReportOptions report;
  auto* report_cmd = app.add_subcommand("report", "Figures, fits.json, report.md/html from done runs");
  report_cmd->add_option("--workspace", report.workspace, "Workspace directory")->capture_default_str();
  report_cmd->add_option("--out", report.out, "Output directory")->capture_default_str();

  ReproduceOptions repro;
  auto* repro_cmd = app.add_subcommand("reproduce-paper",
                                       "Run every campaign of a scale, then write the report");
  repro_cmd->add_option("--scale", repro.scale, "tiny (test), quick (minutes), paper (cluster)")
      ->capture_default_str()->check(CLI::IsMember({"tiny", "quick", "paper"}));
  repro_cmd->add_option("--out", repro.out, "Output directory")->capture_default_str();
  repro_cmd->add_option("--workspace", repro.workspace, "Workspace (default OUT/workspace)");
  repro_cmd->add_option("--jobs,-j", repro.jobs, "Runs in parallel")->capture_default_str()
      ->check(CLI::PositiveNumber);
  repro_cmd->add_option("--executor", repro.executor, "Where runs execute")->capture_default_str()
      ->check(CLI::IsMember({"local", "slurm"}));

  // CLI11 reports a stray word only as "a subcommand is required": name it instead.
  if (argc > 1 && argv[1][0] != '-' && !has_subcommand(app, argv[1])) {
    fmt::print(stderr, "jamflow: unknown subcommand '{}'\nRun with --help for the list.\n", argv[1]);
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // Every command-line mistake is bad input: exit 2 with CLI11's message naming it.
    app.exit(e);
    return 2;
  }

  if (*sim_cmd) return cmd_sim(sim);
  if (*run_cmd) return cmd_run(run);
  if (*worker_cmd) return cmd_worker(worker);
  if (*plan_cmd) return cmd_plan(plan);
  if (*status_cmd) return cmd_status(status);
  if (*table_cmd) return cmd_table(table);
  if (*fit_cmd) return cmd_fit(fit);
  if (*report_cmd) return cmd_report(report);
  if (*repro_cmd) {
    if (repro.workspace.empty()) repro.workspace = repro.out + "/workspace";
    return cmd_reproduce_paper(repro);
  }
  return 2;
}

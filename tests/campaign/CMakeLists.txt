# Suites of jamflow_campaign. Unit suites first; whole-command suites (which start `jamflow`
# and tiny engine runs) after; the SLURM end-to-end test starts a real single-node cluster.
jamflow_test(campaign_unit_tests
  SOURCES test_run_id.cpp test_expansion.cpp test_validation.cpp test_workspace.cpp test_index_freshness.cpp
    test_worker_policy.cpp
  LIBS jamflow_campaign jamflow_sim jamflow_hdf5 fmt::fmt
  LABELS campaign
  TIMEOUT 120)
# `jamflow plan`'s per-run speed model (table, done-run scaling, core-hours).
jamflow_test(campaign_plan_speed_tests
  SOURCES test_plan_speed.cpp
  LIBS jamflow_campaign jamflow_sim fmt::fmt
  LABELS campaign)
jamflow_test(campaign_command_tests
  SOURCES test_commands.cpp
  LIBS jamflow_campaign jamflow_sim fmt::fmt
  LABELS campaign
  TIMEOUT 300)
# Starts a real single-node SLURM (needs root; skipped with the reason printed otherwise).
jamflow_test(campaign_slurm_tests
  SOURCES test_slurm.cpp
  LIBS fmt::fmt nlohmann_json::nlohmann_json
  LABELS campaign slurm
  TIMEOUT 400)

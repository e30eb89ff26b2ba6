# The engine's suites (issue 3). Fast ones run in CI; the stiff near-rigid run is "long".
jamflow_test(test_sim_parameters SOURCES test_parameters.cpp LIBS jamflow_sim LABELS sim)
jamflow_test(test_sim_collisions SOURCES test_binary_collision.cpp LIBS jamflow_sim LABELS sim)
jamflow_test(test_sim_lees_edwards SOURCES test_lees_edwards.cpp LIBS jamflow_sim GSL::gsl OpenMP::OpenMP_CXX LABELS sim)
jamflow_test(test_sim_stress SOURCES test_stress.cpp LIBS jamflow_sim LABELS sim)
jamflow_test(test_sim_mean_flow SOURCES test_mean_flow.cpp LIBS jamflow_sim LABELS sim)
jamflow_test(test_sim_overlap_removal SOURCES test_overlap_removal.cpp LIBS jamflow_sim GSL::gsl LABELS sim)
jamflow_test(test_sim_golden_forces SOURCES test_golden_forces.cpp LIBS jamflow_sim LABELS sim)
jamflow_test(test_sim_conservation SOURCES test_conservation.cpp LIBS jamflow_sim GSL::gsl LABELS sim)
jamflow_test(test_sim_block_average SOURCES test_block_average.cpp LIBS jamflow_sim GSL::gsl LABELS sim)
jamflow_test(test_sim_run SOURCES test_run.cpp LIBS jamflow_sim jamflow_hdf5 LABELS sim)
jamflow_test(test_sim_threads SOURCES test_threads.cpp LIBS jamflow_sim OpenMP::OpenMP_CXX LABELS sim)
jamflow_test(test_sim_thread_split SOURCES test_thread_split.cpp LIBS jamflow_sim LABELS sim)
jamflow_test(test_sim_kick_pending SOURCES test_kick_pending.cpp LIBS jamflow_sim LABELS sim)
jamflow_test(test_sim_cli SOURCES test_cli_sim.cpp LIBS jamflow_sim LABELS sim)
jamflow_test(test_sim_near_rigid SOURCES test_near_rigid_limit.cpp LIBS jamflow_sim LABELS sim)
# The τ_c* = 1.11e-4 case needs ten times the steps per strain (1.4e9 particle-steps), but at
# φ = 0.3 the engine does ~2.9e8 per CPU second: ~5 s of CPU, so it stays in CI.
jamflow_test(test_sim_near_rigid_stiff SOURCES test_near_rigid_limit_long.cpp LIBS jamflow_sim LABELS sim TIMEOUT 600)
# The discrete restitution calibration for e → 1 and the refusal of runs that gain energy.
jamflow_test(test_sim_restitution_calibration SOURCES test_restitution_calibration.cpp LIBS jamflow_sim LABELS sim)
# The blocking error's plateau flag and conservative error (AR(1) series of known τ_int), and
# the engine's `<obs>_err_converged` flags with the adaptive stop that refuses to stop on them.
jamflow_test(test_sim_blocking_plateau SOURCES test_blocking_plateau.cpp LIBS jamflow_sim GSL::gsl LABELS sim)
jamflow_test(test_sim_error_flags SOURCES test_error_flags.cpp LIBS jamflow_sim LABELS sim)
# The adaptive stop's rule on AR(1) series: where it stops and whether its error covers the truth.
jamflow_test(test_sim_adaptive_stop SOURCES test_adaptive_stop.cpp LIBS jamflow_sim GSL::gsl LABELS sim)
# The per-particle arrays start on different cache sets, through list builds and copies.
jamflow_test(test_sim_particle_array SOURCES test_particle_array.cpp LIBS jamflow_sim GSL::gsl LABELS sim)
# The run's thread team: barrier ordering, the ordered loop, sleeping waits, exceptions, solo teams.
jamflow_test(test_sim_step_team SOURCES test_step_team.cpp LIBS jamflow_sim OpenMP::OpenMP_CXX LABELS sim)
jamflow_test(test_sim_bound_team SOURCES test_bound_team.cpp LIBS jamflow_sim OpenMP::OpenMP_CXX LABELS sim
  ENVIRONMENT "GOMP_CPU_AFFINITY=0,1")

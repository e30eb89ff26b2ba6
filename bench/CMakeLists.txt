# Benchmarks. bench_engine: particle-steps per second of the engine (the README's table; a
# plain program: it prints the table itself).
add_executable(bench_engine bench_engine.cpp)
target_link_libraries(bench_engine PRIVATE jamflow_sim jamflow_options Threads::Threads)

# Run time against error (issue 7, bench/study): finite-Δt restitution and the study driver.
add_executable(restitution_vs_dt study/restitution_vs_dt.cpp)
target_link_libraries(restitution_vs_dt PRIVATE jamflow_sim jamflow_options)
add_executable(study study/study_driver.cpp study/study_plan.cpp study/study_analysis.cpp study/study_adaptive.cpp)
target_link_libraries(study PRIVATE jamflow_sim jamflow_campaign jamflow_options Threads::Threads)
# correlation: τ_int and the slow transient of T, P, S in long runs (the mono T* bars).
add_executable(correlation study/correlation.cpp)
target_link_libraries(correlation PRIVATE jamflow_sim jamflow_hdf5 jamflow_options)
# bench_status: `jamflow status` on a synthetic workspace of 100 000 runs (campaign/).
add_executable(bench_status bench_status.cpp)
target_link_libraries(bench_status PRIVATE jamflow_campaign jamflow_hdf5 jamflow_options benchmark::benchmark)
# omp_ceiling: what two threads gain on this machine at the engine's step granularity (README "Speed").
add_executable(omp_ceiling omp_ceiling.cpp)
target_link_libraries(omp_ceiling PRIVATE jamflow_options fmt::fmt OpenMP::OpenMP_CXX)

# Benchmarks (Google Benchmark). bench_engine: particle-steps per second of the engine.
add_executable(bench_engine bench_engine.cpp)
target_link_libraries(bench_engine PRIVATE jamflow_sim jamflow_options benchmark::benchmark)

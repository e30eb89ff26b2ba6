# Benchmarks (Google Benchmark) are added here.

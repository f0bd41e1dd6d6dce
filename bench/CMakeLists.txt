# Benchmarks (build with -DCMAKE_BUILD_TYPE=Release; see bench/RESULTS.md).

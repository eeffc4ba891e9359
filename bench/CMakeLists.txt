# Benchmarks: Google Benchmark executables; scripts/bench.sh runs them and writes JSON results.
add_executable(mapstore_bench mapstore_bench.cc)
target_link_libraries(mapstore_bench PRIVATE cleanmap_mapstore benchmark::benchmark cleanmap_warnings)

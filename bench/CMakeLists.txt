# Benchmarks: Google Benchmark executables; scripts/bench.sh runs them and writes JSON results.
# bench/http_bench.sh drives the running server with wrk.
add_executable(mapstore_bench mapstore_bench.cc)
target_link_libraries(mapstore_bench PRIVATE cleanmap_mapstore benchmark::benchmark cleanmap_warnings)

add_executable(api_bench api_bench.cc)
target_link_libraries(api_bench PRIVATE cleanmap_api benchmark::benchmark cleanmap_warnings)

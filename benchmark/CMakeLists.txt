# Google Benchmark executable (Debian's libbenchmark-dev): speeds, not tests.
# Not registered with CTest, so neither ctest nor CI runs it; see README.md.
add_executable(trayseg_benchmarks
  bench_box2d.cpp
  bench_render.cpp
)
target_link_libraries(trayseg_benchmarks PRIVATE trayseg_app benchmark::benchmark_main)
target_compile_definitions(trayseg_benchmarks PRIVATE TRAYSEG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

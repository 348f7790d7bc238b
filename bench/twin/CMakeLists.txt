add_executable(bench_twin bench_twin.cpp)
target_link_libraries(bench_twin PRIVATE wavetank_twin benchmark::benchmark benchmark::benchmark_main wavetank_warnings)

add_executable(bench_twin bench_twin.cpp bench_scale.cpp)
target_link_libraries(bench_twin PRIVATE wavetank_twin benchmark::benchmark benchmark::benchmark_main wavetank_warnings)
# bench_scale.cpp reads the field scene from sample_data/.
target_compile_definitions(bench_twin PRIVATE WAVETANK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

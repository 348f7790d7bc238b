add_executable(bench_twin bench_twin.cpp bench_scale.cpp)
target_link_libraries(bench_twin PRIVATE wavetank_twin benchmark::benchmark benchmark::benchmark_main wavetank_warnings)
# bench_scale.cpp reads the field scene from sample_data/.
target_compile_definitions(bench_twin PRIVATE WAVETANK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The contact's energy balance on a plate driven through another (docs/twin.md "Crossed cores").
add_executable(drop_energy drop_energy.cpp)
target_link_libraries(drop_energy PRIVATE wavetank_twin wavetank_warnings)
target_include_directories(drop_energy PRIVATE ${PROJECT_SOURCE_DIR}/tests/twin)

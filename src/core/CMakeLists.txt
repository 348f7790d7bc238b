add_library(wavetank_core
  error.cpp
  csv.cpp
  parallel.cpp
  cpu.cpp
  yaml_fields.cpp
  output.cpp
  progress.cpp
  run_file.cpp
  gnuplot.cpp
  periods.cpp
)
target_include_directories(wavetank_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(wavetank_core
  PUBLIC yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE Threads::Threads wavetank_warnings)  # parallel_ranges (read_csv's two halves, the transducers)
# Position independent: the video plugin (a shared module) carries its own copy of core.
# -fno-semantic-interposition keeps -fPIC's code as fast as the executable's (no interposable
# calls between core's own functions).
set_target_properties(wavetank_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(wavetank_core PRIVATE -fno-semantic-interposition)

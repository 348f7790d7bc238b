add_library(wavetank_core
  error.cpp
  csv.cpp
  yaml_fields.cpp
  output.cpp
  progress.cpp
  run_file.cpp
  gnuplot.cpp
)
target_include_directories(wavetank_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(wavetank_core
  PUBLIC yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE wavetank_warnings)

add_library(wavetank_report
  analysis.cpp
  paper.cpp
  figures.cpp
  document.cpp
  cache.cpp
  sweep.cpp
  campaign.cpp
)
target_compile_definitions(wavetank_report PRIVATE WAVETANK_VERSION="${PROJECT_VERSION}")
target_link_libraries(wavetank_report
  PUBLIC wavetank_theory wavetank_core
  PRIVATE wavetank_transducers wavetank_twin
  PRIVATE wavetank_warnings)

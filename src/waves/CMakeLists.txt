add_library(wavetank_waves
  dispersion.cpp
  linear_wave.cpp
)
target_link_libraries(wavetank_waves PUBLIC wavetank_core PRIVATE wavetank_warnings)

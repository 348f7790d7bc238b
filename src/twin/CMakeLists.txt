add_library(wavetank_twin
  shapes.cpp
  contact_normal.cpp
  contact_friction.cpp
  wave_field.cpp
  buoyancy.cpp
  drag.cpp
  broad_phase.cpp
  integrator.cpp
  simulation.cpp
  probes.cpp
  scene.cpp
  twin.cpp
  study.cpp
)
target_link_libraries(wavetank_twin
  PUBLIC wavetank_core wavetank_waves wavetank_theory Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE wavetank_warnings)

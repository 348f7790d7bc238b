add_library(wavetank_twin
  shapes.cpp
  contact_normal.cpp
  core_penetration.cpp
  face_contact.cpp
  contact_friction.cpp
  hooke_history.cpp
  granular.cpp
  wave_field.cpp
  buoyancy.cpp
  drag.cpp
  added_mass.cpp
  broad_phase.cpp
  floe_order.cpp
  integrator.cpp
  pair_distance.cpp
  simulation.cpp
  contact_pass.cpp
  floe_pass.cpp
  simulation_order.cpp
  simulation_state.cpp
  feeder.cpp
  pose_jitter.cpp
  probes.cpp
  scene.cpp
  checkpoint.cpp
  twin.cpp
  study.cpp
)
target_link_libraries(wavetank_twin
  PUBLIC wavetank_core wavetank_waves wavetank_theory Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE GSL::gsl wavetank_warnings)
# The granular kernel's sqrt needs no errno (it never sees a negative argument): without this
# flag GCC guards every sqrt with a compare and a library call (docs/performance.md).
set_source_files_properties(granular.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
# The quadrature's column loop (buoyancy.cpp) is branch-free; GCC vectorises it only when it
# may evaluate both sides of a select (no FP traps are ever enabled: values are unchanged).
set_source_files_properties(buoyancy.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")
# The disc rim search's 16 samples (contact_normal.cpp) vectorise only with a sqrt without errno
# (its argument is a sum of squares, never negative) and a max GCC may evaluate branch-free (no
# FP traps are ever enabled: values are unchanged).
set_source_files_properties(contact_normal.cpp PROPERTIES COMPILE_OPTIONS
                            "-fno-math-errno;-fno-trapping-math")

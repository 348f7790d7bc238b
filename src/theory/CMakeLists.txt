add_library(wavetank_theory
  equilibrium.cpp
  regression.cpp
  fit_table.cpp
)
target_link_libraries(wavetank_theory PUBLIC wavetank_waves PRIVATE GSL::gsl wavetank_warnings)

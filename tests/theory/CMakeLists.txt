wavetank_add_test(test_theory
  SOURCES test_equilibrium.cpp test_regression.cpp test_fit_table.cpp
  LIBS wavetank_theory)

wavetank_add_test(test_theory
  SOURCES test_equilibrium.cpp test_regression.cpp
  LIBS wavetank_theory)

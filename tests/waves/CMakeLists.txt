wavetank_add_test(test_waves
  SOURCES test_dispersion.cpp test_linear_wave.cpp
  LIBS wavetank_waves)

wavetank_add_test(test_core
  SOURCES test_csv.cpp test_parallel.cpp test_yaml_fields.cpp test_output.cpp test_run_file.cpp
    test_gnuplot.cpp test_periods.cpp
  LIBS wavetank_core)

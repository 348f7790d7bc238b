wavetank_add_test(test_report
  SOURCES test_analysis.cpp test_document.cpp test_sweep.cpp
  LIBS wavetank_report)

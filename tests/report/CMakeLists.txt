wavetank_add_test(test_report
  SOURCES test_analysis.cpp test_document.cpp test_sweep.cpp test_figures.cpp
  LIBS wavetank_report wavetank_twin)
wavetank_add_test(test_campaign_e2e
  SOURCES test_campaign_e2e.cpp
  LIBS nlohmann_json::nlohmann_json
  LABELS e2e)

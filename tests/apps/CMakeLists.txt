wavetank_add_test(test_cli
  SOURCES test_cli_basics.cpp test_predict.cpp test_fit.cpp test_sweep_cli.cpp
  LIBS nlohmann_json::nlohmann_json
  LABELS e2e)

wavetank_add_test(test_cli
  SOURCES test_cli_basics.cpp test_predict.cpp test_fit.cpp test_sweep_cli.cpp
    test_video_plugin.cpp
  LIBS nlohmann_json::nlohmann_json
  LABELS e2e)
# `wavetank synth run` closing the loop (issue 6): a 30 s twin run rendered and measured
# again (about 30-45 s wall on the shared machine), so that case is labelled slow; the
# bad-input case is quick and runs under ASan too.
wavetank_add_test(test_synth_run
  SOURCES test_synth_run.cpp
  LIBS nlohmann_json::nlohmann_json
  LABELS e2e
  SLOW_CASES SynthRunEndToEnd.WavesAndThicknessRecoverTheTwinsTruth)

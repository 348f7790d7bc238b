# Transducer part (issue 3): unit tests of each processing step against analytic truth, and
# end-to-end tests of `wavetank waves` on runs written by `wavetank synth waves`.
wavetank_add_test(test_transducers_steps
  SOURCES test_records.cpp test_spectral.cpp test_array_fit.cpp test_statistics.cpp test_synth.cpp
    test_pipeline_accuracy.cpp test_threads.cpp
  LIBS wavetank_transducers OpenMP::OpenMP_CXX
)
wavetank_add_test(test_transducers_cli
  SOURCES test_waves_cli.cpp test_calibrate_cli.cpp
  LIBS wavetank_transducers
  LABELS e2e)
# Quality flags (clipping, aliasing) and the steady window on edited synthetic records.
wavetank_add_test(test_waves_flags
  SOURCES test_waves_flags.cpp
  LIBS wavetank_transducers nlohmann_json::nlohmann_json
  LABELS e2e)

# Reliability (issue 8): the bad-input battery of the commands, output faults (unwritable,
# full, replaced-by-directory targets) and the reproducers of bugs the fuzzers found.
wavetank_add_test(test_reliability
  SOURCES test_bad_input_battery.cpp test_run_file_battery.cpp test_output_faults.cpp
          test_fuzz_regressions.cpp test_kill_resume.cpp
          test_command_battery.cpp
  LIBS wavetank_core wavetank_theory wavetank_video nlohmann_json::nlohmann_json
  LABELS e2e
  # Two campaigns (one killed): 33 s in Release, 410 s under ASan.
  SLOW_CASES CampaignRestart.KilledAfterItsFirstStagesReusesThemAndEndsTheSame)
# Select these with: ctest -L reliability

# Soak: 1e6 twin steps on a dense pile (about a minute of CPU in Release, far more under
# ASan): its own executable, labelled slow (the asan preset skips it).
wavetank_add_test(test_reliability_soak
  SOURCES test_soak.cpp
  LIBS wavetank_twin
  LABELS slow)

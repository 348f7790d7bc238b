# Video part (issue 4): unit tests against analytic/synthetic truth, and end-to-end tests of
# `wavetank synth video` + `wavetank thickness` (and the bad-input contract).
wavetank_add_test(test_video_units
  SOURCES test_camera.cpp test_calibration.cpp test_segmentation.cpp test_analysis.cpp
    test_synth_floes.cpp test_meniscus.cpp
  LIBS wavetank_video
)
wavetank_add_test(test_video_cli
  SOURCES test_thickness_cli.cpp
  LIBS wavetank_video nlohmann_json::nlohmann_json
  LABELS e2e)

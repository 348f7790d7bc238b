add_executable(wavetank
  main.cpp
  cli_common.cpp
  cmd_predict.cpp
  cmd_fit.cpp
  cmd_waves.cpp
  cmd_thickness.cpp
  cmd_twin.cpp
  cmd_campaign.cpp
  cmd_study.cpp
  cmd_synth.cpp
  cmd_calibrate.cpp
  cmd_sweep.cpp
  synth_waves.cpp
  synth_video.cpp
  synth_run.cpp
  calibrate_transducers.cpp
  calibrate_camera.cpp
  calibrate_window.cpp
  study_waves.cpp
  study_thickness.cpp
  study_twin.cpp
)
target_compile_definitions(wavetank PRIVATE WAVETANK_VERSION="${PROJECT_VERSION}")
target_link_libraries(wavetank PRIVATE
  wavetank_core wavetank_waves wavetank_theory wavetank_transducers wavetank_video
  wavetank_twin wavetank_report
  CLI11::CLI11 GSL::gsl OpenMP::OpenMP_CXX wavetank_warnings)

# Under the sanitizers the thin front end is built at -O0 (still instrumented): optimising
# CLI11's and nlohmann's templates made these files 40 % of the asan build (measured: one
# file 75 s at -O2 -g, 46 s at -O1 -g1, 26 s at -O0 -g1), and they do no heavy work.
if(WAVETANK_SANITIZE)
  target_compile_options(wavetank PRIVATE -O0)
endif()

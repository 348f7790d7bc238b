add_executable(wavetank
  main.cpp
  cli_common.cpp
  video_plugin_loader.cpp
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
# No OpenCV in the executable (issue 3: its ~240 shared libraries cost every process 0.25 s
# of loading): the video commands call the plugin below through apps/video_plugin.hpp. Its
# value types are header-only OpenCV, hence the include directories and no OpenCV library.
target_include_directories(wavetank SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(wavetank PRIVATE
  wavetank_core wavetank_waves wavetank_theory wavetank_transducers
  wavetank_twin wavetank_report
  CLI11::CLI11 GSL::gsl OpenMP::OpenMP_CXX ${CMAKE_DL_LIBS} wavetank_warnings)
# Only the libraries the executable really calls are NEEDED (drops e.g. libgsl's cblas).
target_link_options(wavetank PRIVATE -Wl,--as-needed)

# The video plugin: src/video, OpenCV and the OpenCV-using command bodies, next to the
# executable in the build tree (lib/wavetank/ when installed), loaded on first need.
add_library(wavetank_video_plugin MODULE
  video_plugin/entry.cpp
  video_plugin/calibrate_camera.cpp
  video_plugin/calibrate_window.cpp
)
set_target_properties(wavetank_video_plugin PROPERTIES
  PREFIX ""
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(wavetank_video_plugin PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wavetank_video_plugin PRIVATE wavetank_video wavetank_core wavetank_warnings)
# Only the entry is exported (its static libraries' symbols stay inside: fewer dynamic
# symbols to look up when it loads), and every symbol must resolve when it is linked (not
# under the sanitizers: their runtime comes with the executable).
target_link_options(wavetank_video_plugin PRIVATE -Wl,--exclude-libs,ALL -Wl,--as-needed)
if(NOT WAVETANK_SANITIZE)
  target_link_options(wavetank_video_plugin PRIVATE -Wl,--no-undefined)
endif()
add_dependencies(wavetank wavetank_video_plugin)

include(GNUInstallDirs)
install(TARGETS wavetank RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# lib/wavetank, not CMAKE_INSTALL_LIBDIR (multiarch on Debian): the loader looks in bin/../lib/wavetank.
install(TARGETS wavetank_video_plugin LIBRARY DESTINATION lib/wavetank)

# Under the sanitizers the thin front end is built at -O0 (still instrumented): optimising
# CLI11's and nlohmann's templates made these files 40 % of the asan build (measured: one
# file 75 s at -O2 -g, 46 s at -O1 -g1, 26 s at -O0 -g1), and they do no heavy work.
if(WAVETANK_SANITIZE)
  target_compile_options(wavetank PRIVATE -O0)
endif()

# Side-window video: camera/window calibration, frames, segmentation, thickness, boundary, and
# the synthetic renderer. Depends on core only (DESIGN.md); GSL for the Student-t interval.
add_library(wavetank_video
  camera.cpp
  calibration.cpp
  frames.cpp
  grid.cpp
  segmentation.cpp
  meniscus.cpp
  analysis.cpp
  pipeline.cpp
  synth.cpp
  synth_appearance.cpp
  synth_floes.cpp
)
# SYSTEM: OpenCV 4.6 headers trip C++20 enum-arithmetic deprecation warnings that are not ours.
target_include_directories(wavetank_video SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(wavetank_video
  PUBLIC wavetank_core ${OpenCV_LIBS}
  PRIVATE GSL::gsl wavetank_warnings)
# Linked into the video plugin (a shared module, apps/CMakeLists.txt) and the video tests.
set_target_properties(wavetank_video PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(wavetank_video PRIVATE -fno-semantic-interposition)

# Transducer array processing (issue 3): calibration, spectra (FFTW), harmonic fit, k from the
# array, incident/reflected separation, pressure -> elevation, statistics, synthetic runs.
add_library(wavetank_transducers
  records.cpp
  spectral.cpp
  array_fit.cpp
  statistics.cpp
  pipeline.cpp
  synth.cpp
  static_calibration.cpp
  study.cpp
  threads.cpp
)
target_link_libraries(wavetank_transducers
  PUBLIC wavetank_core wavetank_waves PkgConfig::FFTW3
  PRIVATE GSL::gsl Eigen3::Eigen OpenMP::OpenMP_CXX wavetank_warnings)

# Google Benchmark kernels of the transducer pipeline (issue 3), and the numpy side-by-side
# script (compare_numpy.sh, run by hand: it needs the built wavetank).
add_executable(bench_transducers bench_transducers.cpp)
target_link_libraries(bench_transducers PRIVATE wavetank_transducers benchmark::benchmark wavetank_warnings)

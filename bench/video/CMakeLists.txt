# Decode-only against the full thickness measurement on the same MJPG AVI (issue 4 target:
# the measurement runs at >= 50 % of the decode-only frame rate). Run decode_vs_measure.sh.
add_executable(bench_video_decode_vs_measure decode_vs_measure.cpp)
target_link_libraries(bench_video_decode_vs_measure PRIVATE wavetank_video wavetank_warnings)

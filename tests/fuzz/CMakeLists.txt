# libFuzzer targets (issue 8). Configure with the `fuzz` preset (clang, WAVETANK_FUZZ=ON).
# The library code under test is compiled into each target with the fuzzer's
# instrumentation and ASan + UBSan, straight from src/, instead of linking the normal
# (uninstrumented) libraries.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "WAVETANK_FUZZ needs clang (libFuzzer): use `cmake --preset fuzz`")
endif()

# Seconds each fuzz_smoke_* test fuzzes: short for CI; 60 or more when fuzzing on purpose
# (cmake --preset fuzz -DWAVETANK_FUZZ_SECONDS=60, see docs/reliability.md).
set(WAVETANK_FUZZ_SECONDS 10 CACHE STRING "seconds each fuzz_smoke_* test runs its fuzzer")

# The bugs of docs/reliability.md are fixed (c7d9891, 2302a40), so they crash like any other.
# OFF tolerates them again (one commented catch per bug in the targets), for fuzzing an old
# tree or past a newly found bug until its fix lands.
option(WAVETANK_FUZZ_KNOWN_BUGS_FATAL "fuzz targets crash on the known bugs too" ON)

set(wavetank_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer -g)

# wavetank_add_fuzzer(NAME CORPUS dir SOURCES src/... LIBS lib...)
function(wavetank_add_fuzzer name)
  cmake_parse_arguments(F "" "CORPUS" "SOURCES;LIBS" ${ARGN})
  set(sources ${name}.cpp)
  foreach(s ${F_SOURCES})
    list(APPEND sources ${PROJECT_SOURCE_DIR}/src/${s})
  endforeach()
  add_executable(${name} ${sources})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${wavetank_fuzz_flags} -Wall -Wextra -Wpedantic)
  target_link_options(${name} PRIVATE ${wavetank_fuzz_flags})
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_compile_definitions(${name} PRIVATE
    WAVETANK_FUZZ_KNOWN_BUGS_FATAL=$<BOOL:${WAVETANK_FUZZ_KNOWN_BUGS_FATAL}>)

  set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${F_CORPUS})
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${F_CORPUS})
  set(work ${CMAKE_CURRENT_BINARY_DIR}/work/${name})
  file(MAKE_DIRECTORY ${work}/corpus ${work}/artifacts)
  set(inputs ${work}/corpus ${seeds})
  if(EXISTS ${regressions})
    list(APPEND inputs ${regressions})
  endif()
  set(dict ${CMAKE_CURRENT_SOURCE_DIR}/${F_CORPUS}.dict)
  # New inputs go to the build tree (first corpus dir); the seeds in the source tree are
  # read only. Crash reproducers land in work/<target>/artifacts/.
  set(common -artifact_prefix=${work}/artifacts/ -timeout=10 -rss_limit_mb=2048
      -print_final_stats=1)
  if(EXISTS ${dict})
    list(PREPEND common -dict=${dict})
  endif()
  # Replays every seed and every past crash reproducer once: fast, deterministic.
  add_test(NAME fuzz_replay_${name}
           COMMAND ${name} ${common} -runs=0 ${inputs}
           WORKING_DIRECTORY ${work})
  # Fuzzes for a bounded time, one fuzzer at a time (the machine's cores are shared).
  add_test(NAME fuzz_smoke_${name}
           COMMAND ${name} ${common} -max_total_time=${WAVETANK_FUZZ_SECONDS} ${inputs}
           WORKING_DIRECTORY ${work})
  math(EXPR limit "${WAVETANK_FUZZ_SECONDS} + 120")
  set_tests_properties(fuzz_replay_${name} fuzz_smoke_${name} PROPERTIES
                       LABELS fuzz RUN_SERIAL TRUE TIMEOUT ${limit})
endfunction()

enable_testing()
# The top level calls enable_testing() only with WAVETANK_BUILD_TESTS, so in the fuzz preset
# (tests off) ctest at build/fuzz would find nothing: point it at this directory.
if(NOT WAVETANK_BUILD_TESTS)
  file(WRITE ${PROJECT_BINARY_DIR}/CTestTestfile.cmake
       "# written by tests/fuzz/CMakeLists.txt\nsubdirs(\"tests/fuzz\")\n")
endif()

wavetank_add_fuzzer(fuzz_csv CORPUS csv
  SOURCES core/csv.cpp core/error.cpp)
wavetank_add_fuzzer(fuzz_yaml_map CORPUS yaml_map
  SOURCES core/yaml_fields.cpp core/csv.cpp core/error.cpp
  LIBS yaml-cpp)
wavetank_add_fuzzer(fuzz_run_file CORPUS run_file
  SOURCES core/run_file.cpp core/yaml_fields.cpp core/output.cpp core/csv.cpp core/error.cpp
  LIBS yaml-cpp nlohmann_json::nlohmann_json)
wavetank_add_fuzzer(fuzz_fit_table CORPUS fit_table
  SOURCES theory/fit_table.cpp theory/regression.cpp core/output.cpp core/csv.cpp core/error.cpp
  LIBS GSL::gsl nlohmann_json::nlohmann_json)

wavetank_add_fuzzer(fuzz_scene CORPUS scene
  SOURCES twin/scene.cpp waves/dispersion.cpp core/run_file.cpp core/yaml_fields.cpp
          core/output.cpp core/csv.cpp core/error.cpp
  LIBS yaml-cpp nlohmann_json::nlohmann_json GSL::gsl Eigen3::Eigen)
# OpenCV (and FFmpeg under it) is the system's, uninstrumented: coverage guides on our code.
wavetank_add_fuzzer(fuzz_camera CORPUS camera
  SOURCES video/camera.cpp core/output.cpp core/error.cpp
  LIBS ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
wavetank_add_fuzzer(fuzz_frames CORPUS frames
  SOURCES video/frames.cpp core/error.cpp
  LIBS ${OpenCV_LIBS})
foreach(t fuzz_camera fuzz_frames)
  target_include_directories(${t} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
endforeach()

add_custom_target(fuzz_all DEPENDS fuzz_csv fuzz_yaml_map fuzz_run_file fuzz_fit_table fuzz_scene
                                   fuzz_camera fuzz_frames)

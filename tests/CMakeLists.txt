include(GoogleTest)

# wavetank_add_test(NAME SOURCES src... LIBS lib... [LABELS label...])
# One GoogleTest executable per test file group; cases are discovered for ctest.
function(wavetank_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main wavetank_warnings)
  target_compile_definitions(${name} PRIVATE
    WAVETANK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    WAVETANK_EXE="$<TARGET_FILE:wavetank>")
  add_dependencies(${name} wavetank)
  # Known limit: gtest_discover_tests still keeps only the first label despite this escape
  # (see the stop note); executables that must be selectable by a label give it first.
  string(REPLACE ";" "\\;" labels "${T_LABELS}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${labels}")
endfunction()

add_subdirectory(core)
add_subdirectory(waves)
add_subdirectory(theory)
add_subdirectory(apps)
add_subdirectory(transducers)
add_subdirectory(video)
add_subdirectory(twin)
add_subdirectory(report)
add_subdirectory(reliability)

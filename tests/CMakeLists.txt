include(GoogleTest)

# wavetank_add_test(NAME SOURCES src... LIBS lib... [LABELS label...] [SLOW_CASES case...]);
# the part's folder name is always a label too, so `ctest -L twin` or `ctest -LE slow` select
# as expected; SLOW_CASES (Suite.Name) also get `slow` (> 20 s in Release; asan skips them).
# One GoogleTest executable per test file group; cases are discovered for ctest.
function(wavetank_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS;SLOW_CASES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main wavetank_warnings)
  target_compile_definitions(${name} PRIVATE
    WAVETANK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    WAVETANK_EXE="$<TARGET_FILE:wavetank>")
  add_dependencies(${name} wavetank)
  # Labels are set after discovery from the discovered test list: gtest_discover_tests'
  # PROPERTIES splits a list value on the way into its script, so a second label was lost.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_LIST ${name}_TESTS)
  # Every test carries its part's label (the folder name: core, twin, ...) and any given ones.
  get_filename_component(part "${CMAKE_CURRENT_SOURCE_DIR}" NAME)
  list(PREPEND T_LABELS ${part})
  list(REMOVE_DUPLICATES T_LABELS)
  if(T_LABELS)
    set(label_file "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
    file(WRITE "${label_file}"
      "if(${name}_TESTS)\n  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${T_LABELS}\")\nendif()\n")
    set(slow_labels ${T_LABELS} slow)
    foreach(slow_case ${T_SLOW_CASES})
      file(APPEND "${label_file}"
        "list(FIND ${name}_TESTS \"${slow_case}\" at)\nif(at GREATER -1)\n  set_tests_properties(${slow_case} PROPERTIES LABELS \"${slow_labels}\")\nendif()\n")
    endforeach()
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${label_file}")
  endif()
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

# Google Benchmark kernels, one folder per part (bench/<part>/CMakeLists.txt).
foreach(part transducers video twin report)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()

# Tests mirror the stages: tests/<stage>/. tests/fuzz holds libFuzzer targets,
# tests/vm the QEMU guest harness.
foreach(stage IN LISTS SEAMTRACK_STAGES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()
foreach(extra tools fuzz vm)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${extra}/CMakeLists.txt)
    add_subdirectory(${extra})
  endif()
endforeach()

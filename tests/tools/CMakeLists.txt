# End-to-end tests of the executables on real kernel paths (loopback, Unix sockets).
if(TARGET seamd AND TARGET up6-sim AND TARGET seamctl AND TARGET seam-render)
  add_test(NAME seamd.EndToEnd COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/seamd_e2e.sh
           ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
  set_tests_properties(seamd.EndToEnd PROPERTIES LABELS "runtime,tsan" TIMEOUT 120)
endif()
if(TARGET seamd AND TARGET up6-sim)
  add_test(NAME seamd.Weld COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/seamd_weld.sh
           ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
  set_tests_properties(seamd.Weld PROPERTIES LABELS "runtime;tsan" TIMEOUT 180)
endif()

# End-to-end tests of the executables on real kernel paths (loopback, Unix sockets).
add_test(NAME seamd.EndToEnd COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/seamd_e2e.sh
         ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(seamd.EndToEnd PROPERTIES LABELS "runtime,tsan" TIMEOUT 300)
# Installs into a DESTDIR: needs every installed target built (the whole build).
add_test(NAME install.FhsTree COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(install.FhsTree PROPERTIES LABELS "runtime" TIMEOUT 120)
add_test(NAME seamd.Weld COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/seamd_weld.sh
         ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(seamd.Weld PROPERTIES LABELS "runtime;tsan" TIMEOUT 300)
add_test(NAME seamd.WeldingScene COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/seamd_welding_scene.sh
         ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
# Its bound is the controller's accuracy in real time: run alone, so no other test's
# load on the CPU delays its frames (the test runs without SCHED_FIFO).
set_tests_properties(seamd.WeldingScene PROPERTIES LABELS "runtime" TIMEOUT 300 RUN_SERIAL TRUE)
add_test(NAME robot.Cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/robot_cli.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(robot.Cli PROPERTIES LABELS "robot" TIMEOUT 60)
add_test(NAME seam-calib.Cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/seam_calib.sh
         ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(seam-calib.Cli PROPERTIES LABELS "calib" TIMEOUT 300)
add_test(NAME seam-extract.MeasureProfile COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/seam_extract_profile.sh
         ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(seam-extract.MeasureProfile PROPERTIES LABELS "vision" TIMEOUT 120)
add_test(NAME seam-render.Random COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/seam_render_random.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(seam-render.Random PROPERTIES LABELS "sim" TIMEOUT 120)
add_test(NAME seam-extract.Stills COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/seam_extract_stills.sh
         ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(seam-extract.Stills PROPERTIES LABELS "vision" TIMEOUT 120)

# Shared compile settings for every seamtrack target.
add_library(seamtrack_options INTERFACE)
target_compile_options(seamtrack_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
  -Wcast-align -Woverloaded-virtual -Wimplicit-fallthrough)
if(SEAMTRACK_WERROR)
  target_compile_options(seamtrack_options INTERFACE -Werror)
endif()
# In a unity batch every source but the first is an included file, so GCC
# reports test fixtures in anonymous namespaces as subobject linkage.
if(SEAMTRACK_UNITY AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(seamtrack_options INTERFACE -Wno-subobject-linkage)
endif()
# Every function and object in its own section, and the unreferenced ones dropped
# at link time: a tool pulling one member of a library (seamctl: the status-socket
# client) does not drag in the rest of that member's unity batch, nor the shared
# libraries only the rest uses (lld with --as-needed keeps a DT_NEEDED only for
# references from live sections: seamctl loads no OpenCV).
target_compile_options(seamtrack_options INTERFACE -ffunction-sections -fdata-sections)
target_link_options(seamtrack_options INTERFACE LINKER:--gc-sections)
if(SEAMTRACK_SANITIZE)
  target_compile_options(seamtrack_options INTERFACE
    -fsanitize=${SEAMTRACK_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(seamtrack_options INTERFACE -fsanitize=${SEAMTRACK_SANITIZE})
  # GCC 12's -Wmaybe-uninitialized misfires inside libstdc++ (std::regex,
  # std::function) once the sanitizers instrument it; the normal build keeps it.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(seamtrack_options INTERFACE -Wno-maybe-uninitialized)
  endif()
endif()

# seamtrack_stage(NAME SOURCES... [DEPS ...]) -> library seamtrack_<NAME>
function(seamtrack_stage name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(seamtrack_${name} STATIC ${ARG_SOURCES})
  add_library(seamtrack::${name} ALIAS seamtrack_${name})
  target_include_directories(seamtrack_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
  target_link_libraries(seamtrack_${name} PUBLIC seamtrack_options ${ARG_DEPS})
  set_target_properties(seamtrack_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# seamtrack_tool(NAME SOURCES... [DEPS ...] [NO_INSTALL]) -> executable <build>/bin/NAME,
# installed into bin unless NO_INSTALL (test programs).
function(seamtrack_tool name)
  cmake_parse_arguments(ARG "NO_INSTALL" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE seamtrack_options ${ARG_DEPS})
  if(NOT ARG_NO_INSTALL)
    install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endfunction()

# seamtrack_test(NAME SOURCES... [DEPS ...]) -> gtest binary registered with CTest
function(seamtrack_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE seamtrack_options ${ARG_DEPS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    SEAMTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SEAMTRACK_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # Labels: the stage name, plus "tsan" for tests of threaded code (run again under TSan in CI).
  # One label string ("common,tsan"): ctest -L matches it as a regular expression.
  string(REPLACE ";" "," labels "${ARG_LABELS}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${labels}")
endfunction()

# Fuzzing (SEAMTRACK_FUZZ, clang only): every library gets coverage and
# sanitizer instrumentation; seamtrack_fuzz() links libFuzzer's main.
if(SEAMTRACK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SEAMTRACK_FUZZ needs clang++ (CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  target_compile_options(seamtrack_options INTERFACE
    -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(seamtrack_options INTERFACE -fsanitize=address,undefined)
endif()

# seamtrack_fuzz(NAME SOURCES... [DEPS ...]) -> libFuzzer binary <build>/bin/fuzz-NAME
function(seamtrack_fuzz name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(fuzz-${name} ${ARG_SOURCES})
  target_link_libraries(fuzz-${name} PRIVATE seamtrack_options ${ARG_DEPS})
  target_link_options(fuzz-${name} PRIVATE -fsanitize=fuzzer)
endfunction()

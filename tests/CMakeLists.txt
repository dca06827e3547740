# QtTest executables registered with CTest.
#   mavrisk_add_test(NAME SOURCES a.cpp [LIBS ...] [GL] [LABELS ...] [ARGS ...])
# ARGS: command-line arguments of the QtTest run (e.g. the test functions to run).
# GL tests (QOpenGLWidget/VTK) need an X server (the test command runs ctest under xvfb-run);
# the others run on the offscreen platform.
function(mavrisk_add_test name)
  cmake_parse_arguments(T "GL" "" "SOURCES;LIBS;LABELS;ARGS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE Qt6::Test ${T_LIBS} mavrisk_options)
  target_compile_definitions(${name} PRIVATE
    MAVRISK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MAVRISK_BINARY_DIR="${PROJECT_BINARY_DIR}"
    MAVRISK_CLI="$<TARGET_FILE:mavrisk>")
  add_test(NAME ${name} COMMAND ${name} ${T_ARGS})
  if(T_GL)
    set_tests_properties(${name} PROPERTIES LABELS "gl;${T_LABELS}" RUN_SERIAL ON)
  else()
    set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}" ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
  endif()
endfunction()

foreach(part core sim planning campaign search widgets install)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt")
    if((part STREQUAL "widgets" OR part STREQUAL "install") AND NOT MAVRISK_BUILD_GUI)
      continue()
    endif()
    add_subdirectory(${part})
  endif()
endforeach()

# The fuzz entry points: the corpus replay is part of the normal suite (tests/fuzz/CMakeLists.txt).
add_subdirectory(fuzz)

if(MAVRISK_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

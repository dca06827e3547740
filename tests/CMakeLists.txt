# QtTest executables registered with CTest.
#   mavrisk_add_test(NAME SOURCES a.cpp [LIBS ...] [GL] [LABELS ...] [ARGS ...] [COST seconds])
# ARGS: command-line arguments of the QtTest run (e.g. the test functions to run).
# COST: the test's rough run time in the sanitizer tree, so that ctest -j starts the long ones first
#   (a fresh clone has no timing history).
# Functions that repeat a code path to check numbers skip themselves under the sanitizers
# (tests/sanitizers.h).
# GL tests (QOpenGLWidget/VTK) need an X server (the test command runs ctest under xvfb-run);
# the others run on the offscreen platform.
# Qt6::Test compiles the test's source and build folders into it (for QFINDTESTDATA, unused here):
# dropped, so that a test compiles to the same object in every build tree and clone.
get_target_property(qt_test_definitions Qt6::Test INTERFACE_COMPILE_DEFINITIONS)
list(FILTER qt_test_definitions EXCLUDE REGEX "^QT_TESTCASE_")
set_target_properties(Qt6::Test PROPERTIES INTERFACE_COMPILE_DEFINITIONS "${qt_test_definitions}")

function(mavrisk_add_test name)
  cmake_parse_arguments(T "GL" "COST" "SOURCES;LIBS;LABELS;ARGS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  # The test class's moc (the source ends with #include "NAME.moc"), run on the source alone. AUTOMOC
  # would first ask the compiler for its predefined macros and hand moc every include path, which it
  # then reads: about 2.8 s a test and tree on the 2-core machine, where moc on the file alone takes
  # 0.04 s and writes the same file (a test class needs nothing from the headers).
  set_target_properties(${name} PROPERTIES AUTOMOC OFF)
  foreach(source IN LISTS T_SOURCES)
    get_filename_component(base "${source}" NAME_WE)
    set(moc "${CMAKE_CURRENT_BINARY_DIR}/${name}_moc/${base}.moc")
    add_custom_command(OUTPUT "${moc}" COMMAND Qt6::moc "${CMAKE_CURRENT_SOURCE_DIR}/${source}" -o "${moc}"
                       DEPENDS "${source}" Qt6::moc COMMENT "moc ${source}" VERBATIM)
    target_sources(${name} PRIVATE "${moc}")
  endforeach()
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/${name}_moc")
  target_link_libraries(${name} PRIVATE Qt6::Test ${T_LIBS} mavrisk_options)
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}")
  # The test drivers are compiled the same in every tree (tests/test_paths.h), so the sanitizer
  # tree links the objects the release tree compiled (the compiler cache hands them over).
  set_target_properties(${name} PROPERTIES MAVRISK_TEST_DRIVER ON)
  add_test(NAME ${name} COMMAND ${name} ${T_ARGS})
  # MAVRISK_SANITIZED: whether this tree links the sanitizers (tests/sanitizers.h checks its own
  # run-time test against it).
  set(environment "MAVRISK_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "MAVRISK_BINARY_DIR=${PROJECT_BINARY_DIR}"
                  "MAVRISK_CLI=$<TARGET_FILE:mavrisk>" "MAVRISK_SANITIZED=$<BOOL:${MAVRISK_SANITIZE}>")
  if(T_GL)
    set_tests_properties(${name} PROPERTIES LABELS "gl;${T_LABELS}" RUN_SERIAL ON)
  else()
    list(APPEND environment "QT_QPA_PLATFORM=offscreen")
    set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}")
  endif()
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${environment}")
  if(T_COST)
    set_tests_properties(${name} PROPERTIES COST ${T_COST})
  endif()
endfunction()

# The planners' QP through NLopt's dense SLSQP (tests/bench/nlopt_qp.h): the independent solver the QP
# tests check the interior point method against, and the benchmarks' side-by-side; not in the product.
add_library(mavrisk_test_nlopt_qp STATIC bench/nlopt_qp.cpp)
target_link_libraries(mavrisk_test_nlopt_qp PUBLIC mavrisk_planning NLopt::nlopt PRIVATE mavrisk_options)
target_include_directories(mavrisk_test_nlopt_qp PUBLIC "${PROJECT_SOURCE_DIR}")

# One folder per layer of the tree, each test linking the narrowest library it tests.
foreach(part core sim planning campaign search optimise)
  add_subdirectory(${part})
endforeach()
if(MAVRISK_BUILD_GUI)
  foreach(part studio widgets report app install)
    add_subdirectory(${part})
  endforeach()
endif()

if(MAVRISK_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# The fuzz entry points: the corpus replay is part of the normal suite (tests/fuzz/CMakeLists.txt).
add_subdirectory(fuzz)

if(MAVRISK_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

cmake_minimum_required(VERSION 3.25)
# C is enabled because VTK's package config looks for MPI::MPI_C (STACK.md).
project(MavRiskStudio VERSION 0.1.0 DESCRIPTION "Fault-tolerant multirotor design studio" LANGUAGES C CXX)

option(MAVRISK_BUILD_GUI "Build the Qt6/VTK studio (studio/, widgets/, report/, GUI part of app/)" ON)
option(MAVRISK_BUILD_TESTS "Build the QtTest suites" ON)
option(MAVRISK_BUILD_BENCHMARKS "Build the benchmark executable (needs Google Benchmark)" ON)
option(MAVRISK_SANITIZE "Instrument core and its tests with AddressSanitizer + UBSan" OFF)
option(MAVRISK_FUZZ "libFuzzer targets (clang): core + CLI with -fsanitize=fuzzer-no-link,address,undefined" OFF)
option(MAVRISK_TSAN "Instrument everything with ThreadSanitizer (preset tsan)" OFF)
option(MAVRISK_WERROR "Treat compiler warnings as errors (the CI build, .ci/run)" OFF)
# The instrumented trees leave the module out: a sanitizer runtime must be preloaded into Python.
if(MAVRISK_SANITIZE OR MAVRISK_FUZZ OR MAVRISK_TSAN)
  set(mavrisk_python_default OFF)
else()
  set(mavrisk_python_default ON)
endif()
option(MAVRISK_BUILD_PYTHON "Build the mavrisk Python module (pybind11; docs/python.md)" ${mavrisk_python_default})
option(MAVRISK_UNITY_BUILD "Compile the engine's, studio's and CLI's sources in batches of 8 (a quarter less CPU)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# ccache when present; base_dir makes clones and worktrees in other folders share one cache.
find_program(MAVRISK_CCACHE ccache)
if(MAVRISK_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} CCACHE_NOHASHDIR=true
                                ${MAVRISK_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_C_COMPILER_LAUNCHER})
endif()

# Project-wide settings are interface targets that each target links, not global flags.
add_library(mavrisk_options INTERFACE)
target_compile_options(mavrisk_options INTERFACE -Wall -Wextra -Wpedantic -Wno-missing-field-initializers)
# GCC 12 warns -Wrestrict inside libstdc++ for `"literal" + std::string&&` at -O2 and above
# (GCC bug 105329, a false positive); the tree is otherwise warning-free.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(mavrisk_options INTERFACE -Wno-restrict)
endif()
# One Eigen allocator for every object: Eigen takes glibc's malloc, or its own aligned allocator
# when the file is compiled with ASan (Eigen/src/Core/util/Memory.h), and the sanitizer tree links
# the instrumented engine with uninstrumented test drivers that free the engine's matrices.
target_compile_definitions(mavrisk_options INTERFACE EIGEN_MALLOC_ALREADY_ALIGNED=0)
# The sanitizer tree instruments the engine and the CLI (at -O1, with asserts and line tables); the
# test drivers (MAVRISK_TEST_DRIVER, tests/CMakeLists.txt) keep the release flags, so that the
# compiler cache hands the release tree's test objects over, and only link the runtime.
set(mavrisk_instrumented 0)
if(MAVRISK_SANITIZE)
  set(mavrisk_instrumented "$<NOT:$<BOOL:$<TARGET_PROPERTY:MAVRISK_TEST_DRIVER>>>")
endif()
if(MAVRISK_WERROR)
  # The release build is the warnings gate; the instrumented -O1 engine is not.
  target_compile_options(mavrisk_options INTERFACE $<$<NOT:${mavrisk_instrumented}>:-Werror>)
endif()
if(MAVRISK_SANITIZE)
  target_compile_options(mavrisk_options INTERFACE
    "$<${mavrisk_instrumented}:-O1;-g1;-UNDEBUG;-fsanitize=address,undefined;-fno-omit-frame-pointer;-fno-sanitize-recover=undefined>")
  target_link_options(mavrisk_options INTERFACE -fsanitize=address,undefined)
endif()
if(MAVRISK_FUZZ)
  target_compile_options(mavrisk_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                                                   -fno-sanitize-recover=undefined)
  target_link_options(mavrisk_options INTERFACE -fsanitize=address,undefined)
endif()
if(MAVRISK_TSAN)
  target_compile_options(mavrisk_options INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(mavrisk_options INTERFACE -fsanitize=thread)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(NLopt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

set(MAVRISK_RESOURCE_DIR "${PROJECT_SOURCE_DIR}/resources")
set(MAVRISK_PROJECTS_DIR "${PROJECT_SOURCE_DIR}/projects")

# The libraries and executables of the product compile their sources in batches (unity build):
# a cold build parses the Eigen, CGAL, Qt and VTK headers once per batch instead of once per file
# (measured on the engine: 26 % less CPU). The test drivers stay one file each (below), so that
# they compile to the same object in every tree and the compiler cache hands them over.
set(CMAKE_UNITY_BUILD ${MAVRISK_UNITY_BUILD})
set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)

add_subdirectory(core)

if(MAVRISK_BUILD_GUI)
  find_package(Qt6 6.2 REQUIRED COMPONENTS Core Gui Widgets OpenGL OpenGLWidgets Charts Svg PrintSupport Test)
  find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel CommonExecutionModel RenderingCore
               RenderingOpenGL2 InteractionStyle RenderingAnnotation RenderingFreeType FiltersSources
               FiltersCore FiltersGeneral ChartsCore ViewsContext2D RenderingContextOpenGL2 IOImage IOXML)
  set(CMAKE_AUTOMOC ON)
  set(CMAKE_AUTORCC ON)
  add_subdirectory(studio)
  add_subdirectory(widgets)
  add_subdirectory(report)
  add_subdirectory(app)
elseif(MAVRISK_BUILD_TESTS)
  find_package(Qt6 6.2 REQUIRED COMPONENTS Core Test)
  set(CMAKE_AUTOMOC ON)
  add_subdirectory(app)
else()
  add_subdirectory(app)
endif()

set(CMAKE_UNITY_BUILD OFF)
if(MAVRISK_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(MAVRISK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
elseif(MAVRISK_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# The Qt-free engine. CGAL is confined to hull_cgal.cpp (slow, memory-hungry to compile).
add_library(mavrisk_core STATIC
  airframe.cpp
  actuation.cpp
  bvls.cpp
  faults.cpp
  admissible_set.cpp
  sections.cpp
  controllability.cpp
  hull_cgal.cpp
  project.cpp
  output_files.cpp
  paper_check.cpp
  trajectory.cpp
  exports.cpp
)
target_include_directories(mavrisk_core PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(mavrisk_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json mavrisk_options
  PRIVATE CGAL::CGAL NLopt::nlopt)
target_compile_definitions(mavrisk_core PUBLIC MAVRISK_VERSION="${PROJECT_VERSION}")

# Subsystems added by later work attach their sources to the same library.
foreach(part sim planning exchange)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt")
    add_subdirectory(${part})
  endif()
endforeach()

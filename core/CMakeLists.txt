# The Qt-free engine. CGAL is confined to hull_cgal.cpp (slow, memory-hungry to compile).

# The paper's printed tables are compiled in (embeddedPaperTablesJson): no resource path is baked
# into the binaries, so an installed mavrisk works without the source tree.
set(MAVRISK_PAPER_TABLES_FILE "${PROJECT_SOURCE_DIR}/resources/paper_tables.json")
file(READ "${MAVRISK_PAPER_TABLES_FILE}" MAVRISK_PAPER_TABLES_JSON)
configure_file(paper_tables_data.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/paper_tables_data.cpp" @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${MAVRISK_PAPER_TABLES_FILE}")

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
  flight.cpp
  output_files.cpp
  paper_check.cpp
  trajectory.cpp
  exports.cpp
  "${CMAKE_CURRENT_BINARY_DIR}/paper_tables_data.cpp"
)
target_include_directories(mavrisk_core PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(mavrisk_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json mavrisk_options
  PRIVATE CGAL::CGAL NLopt::nlopt)
target_compile_definitions(mavrisk_core PUBLIC MAVRISK_VERSION="${PROJECT_VERSION}")

# Subsystems added by later work attach their sources to the same library.
foreach(part sim planning exchange campaign search)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt")
    add_subdirectory(${part})
  endif()
endforeach()

# The paper's model and the fault analysis: airframe, actuation matrix, BVLS, controllability of
# every fault case, admissible sets (zonotopes, hulls, sections, the 6-D wrench), the flat-output
# trajectories planning and simulation share, and the paper check. CGAL is confined to
# hull_cgal.cpp (slow, memory-hungry to compile).

# The paper's printed tables are compiled in (embeddedPaperTablesJson): no resource path is baked
# into the binaries, so an installed mavrisk works without the source tree.
set(MAVRISK_PAPER_TABLES_FILE "${PROJECT_SOURCE_DIR}/resources/paper_tables.json")
file(READ "${MAVRISK_PAPER_TABLES_FILE}" MAVRISK_PAPER_TABLES_JSON)
configure_file(paper_tables_data.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/paper_tables_data.cpp" @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${MAVRISK_PAPER_TABLES_FILE}")

add_library(mavrisk_analysis STATIC
  airframe.cpp
  actuation.cpp
  bvls.cpp
  faults.cpp
  admissible_set.cpp
  wrench6d.cpp
  sections.cpp
  controllability.cpp
  hull_cgal.cpp
  paper_check.cpp
  trajectory.cpp
  exports.cpp
  fault_audit.cpp
  "${CMAKE_CURRENT_BINARY_DIR}/paper_tables_data.cpp"
)
target_link_libraries(mavrisk_analysis PUBLIC mavrisk_base Eigen3::Eigen PRIVATE CGAL::CGAL)
if(MAVRISK_SANITIZE)
  # UBSan doubles this file's compile time in the sanitizer tree (CGAL's exact-predicate templates,
  # 157 s against 71 s with ASan alone); ASan still instruments it, and hulls are cross-checked
  # against the zonotope generators by test_admissible_set and test_wrench6d.
  set_source_files_properties(hull_cgal.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=undefined)
endif()

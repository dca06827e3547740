# The Qt-free engine, one library per layer (docs/DESIGN.md):
#   mavrisk_analysis  airframe, actuation, fault analysis, admissible sets, hulls, the paper check
#   mavrisk_planning  trajectory optimisation and the design procedure (core/planning)
#   mavrisk_sim       the 6-DOF flight simulation (core/sim)
#   mavrisk_exchange  flight-stack and simulator formats (core/exchange)
#   mavrisk_core      projects, plan flights and fault campaigns (core/campaign) over all of them
#   mavrisk_campaign  an alias of mavrisk_core for the campaign's users (projects store campaigns)
#   mavrisk_search    the layout search (core/search)
# CGAL is confined to hull_cgal.cpp (slow, memory-hungry to compile).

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
  output_files.cpp
  input_files.cpp
  paper_check.cpp
  trajectory.cpp
  exports.cpp
  parallel.cpp
  "${CMAKE_CURRENT_BINARY_DIR}/paper_tables_data.cpp"
)
target_include_directories(mavrisk_analysis PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(mavrisk_analysis
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json mavrisk_options
  PRIVATE CGAL::CGAL)
target_compile_definitions(mavrisk_analysis PUBLIC MAVRISK_VERSION="${PROJECT_VERSION}")
if(MAVRISK_SANITIZE)
  # UBSan doubles this file's compile time in the sanitizer tree (CGAL's exact-predicate templates,
  # 157 s against 71 s with ASan alone); ASan still instruments it, and hulls are cross-checked
  # against the zonotope generators by test_admissible_set and test_wrench6d.
  set_source_files_properties(hull_cgal.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=undefined)
endif()

add_subdirectory(planning)
add_subdirectory(sim)
add_subdirectory(exchange)

# The campaign engine (core/campaign) is compiled into mavrisk_core: projects store campaign
# results (results.campaign), so loading a project parses them; mavrisk_campaign names the part.
find_package(Threads REQUIRED)
add_library(mavrisk_core STATIC
  project.cpp
  flight.cpp
  campaign/campaign.cpp
  campaign/campaign_json.cpp
)
target_link_libraries(mavrisk_core PUBLIC mavrisk_analysis mavrisk_planning mavrisk_sim mavrisk_exchange
                                   PRIVATE Threads::Threads)

# Subsystems on top of mavrisk_core, each its own library.
foreach(part campaign search)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt")
    add_subdirectory(${part})
  endif()
endforeach()

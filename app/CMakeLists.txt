# One executable: `mavrisk` with a command runs headless; without one it opens the studio.
add_library(mavrisk_cli STATIC
  cli.cpp
  cli_analyze.cpp
  cli_hull.cpp
  cli_preset.cpp
  cli_paper_check.cpp
  cli_simulate.cpp
  cli_plan.cpp
  cli_exchange.cpp
)
target_include_directories(mavrisk_cli PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(mavrisk_cli PUBLIC mavrisk_core mavrisk_options)
target_compile_definitions(mavrisk_cli PRIVATE
  MAVRISK_RESOURCE_DIR="${MAVRISK_RESOURCE_DIR}" MAVRISK_PROJECTS_DIR="${MAVRISK_PROJECTS_DIR}")

add_executable(mavrisk main.cpp)
target_link_libraries(mavrisk PRIVATE mavrisk_cli mavrisk_options)
target_compile_definitions(mavrisk PRIVATE MAVRISK_PROJECTS_DIR="${MAVRISK_PROJECTS_DIR}")
if(TARGET mavrisk_widgets AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/studio.cpp")
  target_sources(mavrisk PRIVATE studio.cpp cli_report.cpp)
  target_link_libraries(mavrisk PRIVATE mavrisk_widgets)
  target_compile_definitions(mavrisk PRIVATE MAVRISK_WITH_GUI=1)
  install(TARGETS mavrisk RUNTIME DESTINATION bin)
endif()

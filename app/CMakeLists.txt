# One executable: `mavrisk` with a command runs headless; without one it opens the studio.

# How the allocator keeps freed memory, set by each executable at its start.
add_library(mavrisk_process_memory STATIC process_memory.cpp)
target_include_directories(mavrisk_process_memory PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(mavrisk_process_memory PRIVATE mavrisk_options)

add_library(mavrisk_cli STATIC
  cli.cpp
  cli_progress.cpp
  cli_analyze.cpp
  cli_audit.cpp
  cli_contingency.cpp
  cli_hull.cpp
  cli_preset.cpp
  cli_paper_check.cpp
  cli_simulate.cpp
  cli_plan.cpp
  cli_campaign.cpp
  cli_exchange.cpp
  cli_search.cpp
  cli_optimize.cpp
  cli_wrench.cpp
  cli_air.cpp
)
target_include_directories(mavrisk_cli PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(mavrisk_cli PUBLIC mavrisk_process_memory mavrisk_project mavrisk_campaign mavrisk_search mavrisk_optimise mavrisk_exchange mavrisk_options)

# `mavrisk` links the engine only (no Qt, no VTK: headless runs start in milliseconds); the studio
# and `report` are `mavrisk-studio`, which `mavrisk` starts in its place when asked for them.
add_executable(mavrisk main.cpp)
target_link_libraries(mavrisk PRIVATE mavrisk_cli mavrisk_options)
# The C++ runtime linked in: a batch of thousands of short runs pays the dynamic loader's
# relocations of libstdc++ on every start (about 1.5 ms of 12 ms for `analyze` on an idle machine).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT (MAVRISK_SANITIZE OR MAVRISK_TSAN OR MAVRISK_FUZZ))
  target_link_options(mavrisk PRIVATE -static-libstdc++ -static-libgcc)
endif()
install(TARGETS mavrisk RUNTIME DESTINATION bin)

# The sample projects beside the binaries as in an install (<prefix>/share/mavrisk/projects): the
# studio finds them relative to its executable, in the build tree and installed alike.
add_custom_target(mavrisk_sample_projects ALL
  COMMAND "${CMAKE_COMMAND}" -E copy_directory "${MAVRISK_PROJECTS_DIR}" "${PROJECT_BINARY_DIR}/share/mavrisk/projects"
  COMMENT "Copying the sample projects to share/mavrisk/projects")
install(DIRECTORY "${MAVRISK_PROJECTS_DIR}/" DESTINATION share/mavrisk/projects FILES_MATCHING PATTERN "*.json")
install(FILES "${PROJECT_SOURCE_DIR}/README.md" "${PROJECT_SOURCE_DIR}/docs/paper-errata.md"
              "${PROJECT_SOURCE_DIR}/docs/DESIGN.md" "${PROJECT_SOURCE_DIR}/docs/wrench-6d.md"
              "${PROJECT_SOURCE_DIR}/docs/fault-audit.md"
              "${PROJECT_SOURCE_DIR}/docs/flight-stacks.md" "${PROJECT_SOURCE_DIR}/docs/user-guide.md"
              "${PROJECT_SOURCE_DIR}/docs/cli.md" "${PROJECT_SOURCE_DIR}/docs/project-format.md"
              "${PROJECT_SOURCE_DIR}/docs/engine.md" "${PROJECT_SOURCE_DIR}/docs/findings.md"
              "${PROJECT_SOURCE_DIR}/docs/benchmarks.md" "${PROJECT_SOURCE_DIR}/docs/development.md"
        DESTINATION share/doc/mavrisk)

if(MAVRISK_BUILD_GUI)
  # The studio's main window: the docks, views and menus of widgets/ and the report, assembled.
  add_library(mavrisk_main_window STATIC
    main_window.cpp
    studio.cpp
    "${MAVRISK_RESOURCE_DIR}/studio.qrc"
  )
  target_link_libraries(mavrisk_main_window
    PUBLIC mavrisk_widgets_airframe mavrisk_widgets_mission mavrisk_report mavrisk_process_memory
    PRIVATE Qt6::Svg)  # the window icon is SVG
  vtk_module_autoinit(TARGETS mavrisk_main_window MODULES ${VTK_LIBRARIES})

  # Desktop integration, installed with `cmake --install`.
  install(FILES "${MAVRISK_RESOURCE_DIR}/mavrisk.desktop" DESTINATION share/applications)
  install(FILES "${MAVRISK_RESOURCE_DIR}/icons/mavrisk.svg"
          DESTINATION share/icons/hicolor/scalable/apps)

  add_executable(mavrisk-studio studio_main.cpp cli_report.cpp)
  target_link_libraries(mavrisk-studio PRIVATE mavrisk_cli mavrisk_main_window mavrisk_options)
  add_dependencies(mavrisk-studio mavrisk_sample_projects)
  # Running `mavrisk` (tests, users) may start mavrisk-studio: build it with it.
  add_dependencies(mavrisk mavrisk-studio)
  install(TARGETS mavrisk-studio RUNTIME DESTINATION bin)
endif()

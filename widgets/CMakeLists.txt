# The studio's widgets: Document + undo commands, editors, views, the VTK-in-Qt6 bridge and the
# typed background jobs (background_job.h). The main window lives here too so that tests can drive
# it; app/ stays thin.
find_package(Qt6 REQUIRED COMPONENTS Concurrent)

add_library(mavrisk_widgets STATIC
  vtk_view.cpp
  document.cpp
  commands.cpp
  background_job.cpp
  rotor_layout_view.cpp
  rotor_table_model.cpp
  rotor_editor.cpp
  fault_table_model.cpp
  fault_matrix_view.cpp
  admissible_set_view.cpp
  hover_section_view.cpp
  airframe_dialogs.cpp
  mesh_export.cpp
  version_info.cpp
  mission_editor.cpp
  waypoint_table_model.cpp
  planner_panel.cpp
  path_view.cpp
  path_scene.cpp
  readiness_map_view.cpp
  simulation_panel.cpp
  simulation_plots.cpp
  report.cpp
  report_figures.cpp
  report_plots.cpp
  main_window.cpp
  autosave.cpp
  "${MAVRISK_RESOURCE_DIR}/studio.qrc"
)
target_include_directories(mavrisk_widgets PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(mavrisk_widgets
  PUBLIC mavrisk_core mavrisk_options
         Qt6::Widgets Qt6::OpenGLWidgets Qt6::OpenGL Qt6::Charts Qt6::Svg Qt6::PrintSupport Qt6::Concurrent
         ${VTK_LIBRARIES}
  PRIVATE NLopt::nlopt)
# CGAL's version header only (no CGAL code is compiled here).
target_include_directories(mavrisk_widgets PRIVATE ${CGAL_INCLUDE_DIRS})
vtk_module_autoinit(TARGETS mavrisk_widgets MODULES ${VTK_LIBRARIES})

# Desktop integration, installed with `cmake --install`.
install(FILES "${MAVRISK_RESOURCE_DIR}/mavrisk.desktop" DESTINATION share/applications)
install(FILES "${MAVRISK_RESOURCE_DIR}/icons/mavrisk.svg"
        DESTINATION share/icons/hicolor/scalable/apps)

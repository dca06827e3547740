# Shared by every view: the VTK-in-Qt6 bridge (VtkView), colours, the painted plot frame with its
# tick rule, CSV quoting, mesh export and the library versions shown in About.
add_library(mavrisk_widgets_common STATIC
  vtk_view.cpp
  scene_band.cpp
  vtk_fonts.cpp
  mesh_export.cpp
  plot_frame.cpp
  version_info.cpp
  table_model.cpp
  wheel_guard.cpp
  welcome_panel.cpp
)
target_include_directories(mavrisk_widgets_common PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(mavrisk_widgets_common
  PUBLIC mavrisk_analysis mavrisk_options Qt6::Widgets Qt6::OpenGLWidgets Qt6::OpenGL ${VTK_LIBRARIES}
  PRIVATE NLopt::nlopt)
# CGAL's version header only (no CGAL code is compiled here).
target_include_directories(mavrisk_widgets_common PRIVATE ${CGAL_INCLUDE_DIRS})
vtk_module_autoinit(TARGETS mavrisk_widgets_common MODULES ${VTK_LIBRARIES})

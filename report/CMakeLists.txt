# Project reports: the content (sections, tables, figures), its HTML, the PDF pagination and the
# table files. Figures reuse the studio's views (paths, readiness map, simulation charts).
add_library(mavrisk_report STATIC
  report.cpp
  report_content.cpp
  report_html.cpp
  report_pdf.cpp
  report_tables.cpp
  report_figures.cpp
  report_plots.cpp
)
target_include_directories(mavrisk_report PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(mavrisk_report PUBLIC mavrisk_document mavrisk_widgets_mission mavrisk_widgets_common)
vtk_module_autoinit(TARGETS mavrisk_report MODULES ${VTK_LIBRARIES})

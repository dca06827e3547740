# The studio's widgets, by feature (docs/DESIGN.md): common/ (shared by all views), airframe/,
# mission/; the main window here links them with the report. app/ only creates the window.
add_subdirectory(common)
add_subdirectory(airframe)
add_subdirectory(mission)

add_library(mavrisk_widgets STATIC
  main_window.cpp
  "${MAVRISK_RESOURCE_DIR}/studio.qrc"
)
target_link_libraries(mavrisk_widgets
  PUBLIC mavrisk_widgets_airframe mavrisk_widgets_mission mavrisk_report
  PRIVATE Qt6::Svg)  # the window icon is SVG
vtk_module_autoinit(TARGETS mavrisk_widgets MODULES ${VTK_LIBRARIES})

# Desktop integration, installed with `cmake --install`.
install(FILES "${MAVRISK_RESOURCE_DIR}/mavrisk.desktop" DESTINATION share/applications)
install(FILES "${MAVRISK_RESOURCE_DIR}/icons/mavrisk.svg"
        DESTINATION share/icons/hicolor/scalable/apps)

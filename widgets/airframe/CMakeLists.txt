# The airframe side of the studio: rotor layout and table, fault matrix, admissible-set and hover
# section views, airframe dialogs, the layout search and geometry optimiser panels, the fault audit panel.
add_library(mavrisk_widgets_airframe STATIC
  rotor_layout_view.cpp
  rotor_table_model.cpp
  rotor_editor.cpp
  fault_table_model.cpp
  fault_matrix_view.cpp
  admissible_set_view.cpp
  hover_section_view.cpp
  airframe_dialogs.cpp
  layout_search_panel.cpp
  fault_audit_panel.cpp
  geometry_optimiser_panel.cpp
)
target_link_libraries(mavrisk_widgets_airframe PUBLIC mavrisk_document mavrisk_widgets_common mavrisk_search mavrisk_optimise
                      Qt6::Charts)
vtk_module_autoinit(TARGETS mavrisk_widgets_airframe MODULES ${VTK_LIBRARIES})

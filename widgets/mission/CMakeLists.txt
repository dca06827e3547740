# The mission side of the studio: mission editor, planner comparison, 3-D path and readiness map,
# the Simulation dock and its charts, the Campaign dock and its painted survival maps.
add_library(mavrisk_widgets_mission STATIC
  mission_editor.cpp
  waypoint_table_model.cpp
  planner_settings_form.cpp
  planner_results_view.cpp
  planner_panel.cpp
  path_view.cpp
  path_scene.cpp
  readiness_map_view.cpp
  contingency_map_view.cpp
  detection_choice.cpp
  contingency_choice.cpp
  simulation_panel.cpp
  simulation_plots.cpp
  campaign_map.cpp
  campaign_panel.cpp
)
target_link_libraries(mavrisk_widgets_mission PUBLIC mavrisk_document mavrisk_campaign mavrisk_widgets_common Qt6::Charts)
vtk_module_autoinit(TARGETS mavrisk_widgets_mission MODULES ${VTK_LIBRARIES})

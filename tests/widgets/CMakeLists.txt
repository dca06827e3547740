# Widget tests: non-GL ones on the offscreen platform, GL ones (VTK views) under X.
mavrisk_add_test(test_rotor_editor SOURCES test_rotor_editor.cpp LIBS mavrisk_widgets_airframe)
mavrisk_add_test(test_fault_matrix SOURCES test_fault_matrix.cpp LIBS mavrisk_widgets_airframe)
mavrisk_add_test(test_set_views SOURCES test_set_views.cpp LIBS mavrisk_widgets_airframe GL)
mavrisk_add_test(test_dialogs SOURCES test_dialogs.cpp LIBS mavrisk_widgets_airframe)
mavrisk_add_test(test_layout_search_panel SOURCES test_layout_search_panel.cpp LIBS mavrisk_widgets_airframe)
mavrisk_add_test(test_fault_audit_panel SOURCES test_fault_audit_panel.cpp LIBS mavrisk_widgets_airframe)
mavrisk_add_test(test_geometry_optimiser_panel SOURCES test_geometry_optimiser_panel.cpp LIBS mavrisk_widgets_airframe)

# Mission studio: mission editor, planner panel, path views, simulation and campaign panels.
mavrisk_add_test(test_mission_editor SOURCES test_mission_editor.cpp LIBS mavrisk_widgets_mission)
mavrisk_add_test(test_planner_panel SOURCES test_planner_panel.cpp LIBS mavrisk_widgets_mission)
mavrisk_add_test(test_path_views SOURCES test_path_views.cpp LIBS mavrisk_widgets_mission GL)
mavrisk_add_test(test_simulation_panel SOURCES test_simulation_panel.cpp LIBS mavrisk_widgets_mission)
mavrisk_add_test(test_campaign_panel SOURCES test_campaign_panel.cpp LIBS mavrisk_widgets_mission mavrisk_report)

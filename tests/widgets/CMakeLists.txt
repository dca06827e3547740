# Widget tests: non-GL ones on the offscreen platform, GL ones (VTK views, main window) under X.
mavrisk_add_test(widgets_document SOURCES test_document.cpp LIBS mavrisk_widgets)
mavrisk_add_test(widgets_background_job SOURCES test_background_job.cpp LIBS mavrisk_jobs)
mavrisk_add_test(widgets_rotor_editor SOURCES test_rotor_editor.cpp LIBS mavrisk_widgets)
mavrisk_add_test(widgets_fault_matrix SOURCES test_fault_matrix.cpp LIBS mavrisk_widgets)
mavrisk_add_test(widgets_set_views SOURCES test_set_views.cpp LIBS mavrisk_widgets GL)
mavrisk_add_test(widgets_main_window SOURCES test_main_window.cpp LIBS mavrisk_widgets GL)
mavrisk_add_test(widgets_dialogs SOURCES test_dialogs.cpp LIBS mavrisk_widgets)
mavrisk_add_test(widgets_layout_search_panel SOURCES test_layout_search_panel.cpp LIBS mavrisk_widgets_airframe)

# Mission studio: mission editor, planner panel, path views, simulation panel, reports.
mavrisk_add_test(widgets_mission_editor SOURCES test_mission_editor.cpp LIBS mavrisk_widgets)
mavrisk_add_test(widgets_planner_panel SOURCES test_planner_panel.cpp LIBS mavrisk_widgets)
mavrisk_add_test(widgets_path_views SOURCES test_path_views.cpp LIBS mavrisk_widgets GL)
mavrisk_add_test(widgets_simulation_panel SOURCES test_simulation_panel.cpp LIBS mavrisk_widgets)
mavrisk_add_test(widgets_campaign_panel SOURCES test_campaign_panel.cpp LIBS mavrisk_widgets)
mavrisk_add_test(widgets_report SOURCES test_report.cpp LIBS mavrisk_widgets GL)

# Never lose work (docs/user-guide.md): the real studio process killed with unsaved edits, then recovered.
mavrisk_add_test(widgets_recovery SOURCES test_recovery.cpp GL)
add_dependencies(widgets_recovery mavrisk)

# Widget tests: non-GL ones on the offscreen platform, GL ones (VTK views, main window) under X.
mavrisk_add_test(widgets_document SOURCES test_document.cpp LIBS mavrisk_widgets)
mavrisk_add_test(widgets_rotor_editor SOURCES test_rotor_editor.cpp LIBS mavrisk_widgets)
mavrisk_add_test(widgets_fault_matrix SOURCES test_fault_matrix.cpp LIBS mavrisk_widgets)
mavrisk_add_test(widgets_set_views SOURCES test_set_views.cpp LIBS mavrisk_widgets GL)
mavrisk_add_test(widgets_main_window SOURCES test_main_window.cpp LIBS mavrisk_widgets GL)
mavrisk_add_test(widgets_dialogs SOURCES test_dialogs.cpp LIBS mavrisk_widgets)

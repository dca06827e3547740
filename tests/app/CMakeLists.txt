# The studio as a whole: the main window, and the real studio process killed with unsaved edits,
# then recovered (docs/user-guide.md).
mavrisk_add_test(test_main_window SOURCES test_main_window.cpp LIBS mavrisk_main_window GL)

# The studio with the drivers of the tests and the documentation's screenshots (docs/development.md);
# built with the tests, never installed.
add_executable(mavrisk-studio-test studio_test_main.cpp)
target_link_libraries(mavrisk-studio-test PRIVATE mavrisk_main_window mavrisk_options)
add_dependencies(mavrisk-studio-test mavrisk_sample_projects)

mavrisk_add_test(test_recovery SOURCES test_recovery.cpp GL)
add_dependencies(test_recovery mavrisk-studio-test)

# Contingency in the studio: the map, its background computation and stored tree, the Simulation and
# Campaign docks with contingency, the drawn branch, the report section, the layout at two sizes.
mavrisk_add_test(test_contingency_studio SOURCES test_contingency_studio.cpp LIBS mavrisk_main_window GL)

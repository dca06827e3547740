# Geometry optimiser (docs/engine.md): the engine and the CLI.
mavrisk_add_test(test_geometry_optimiser SOURCES test_geometry_optimiser.cpp
                 LIBS mavrisk_optimise mavrisk_search mavrisk_project LABELS optimise COST 15)
mavrisk_add_test(test_optimize_cli SOURCES test_optimize_cli.cpp LIBS mavrisk_optimise mavrisk_project LABELS optimise)
add_dependencies(test_optimize_cli mavrisk)

# Geometry optimiser (docs/engine.md): the engine and the CLI.
mavrisk_add_test(test_geometry_optimiser SOURCES test_geometry_optimiser.cpp
                 LIBS mavrisk_optimise mavrisk_search mavrisk_project LABELS optimise COST 15)

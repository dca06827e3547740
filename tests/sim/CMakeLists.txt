# Simulation (issue 5): plant, controller, estimator, closed loop, project block and CLI.
mavrisk_add_test(test_sim_trajectory SOURCES test_sim_trajectory.cpp LIBS mavrisk_core LABELS sim)
mavrisk_add_test(test_sim_plant SOURCES test_sim_plant.cpp LIBS mavrisk_core LABELS sim)
mavrisk_add_test(test_sim_control SOURCES test_sim_control.cpp LIBS mavrisk_core LABELS sim)
mavrisk_add_test(test_sim_rls SOURCES test_sim_rls.cpp LIBS mavrisk_core LABELS sim)
mavrisk_add_test(test_sim_flight SOURCES test_sim_flight.cpp LIBS mavrisk_core LABELS sim)
mavrisk_add_test(test_sim_json SOURCES test_sim_json.cpp LIBS mavrisk_core LABELS sim)
mavrisk_add_test(test_sim_cli SOURCES test_sim_cli.cpp LIBS mavrisk_core LABELS sim)
add_dependencies(test_sim_cli mavrisk)

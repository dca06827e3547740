# Planner tests (issue 4).
mavrisk_add_test(test_plan_qp SOURCES test_plan_qp.cpp LIBS mavrisk_core)
mavrisk_add_test(test_plan_planner SOURCES test_plan_planner.cpp LIBS mavrisk_core)
mavrisk_add_test(test_plan_design SOURCES test_plan_design.cpp LIBS mavrisk_core)
mavrisk_add_test(test_plan_mission SOURCES test_plan_mission.cpp LIBS mavrisk_core)
mavrisk_add_test(test_mission_generators SOURCES test_mission_generators.cpp LIBS mavrisk_core)
mavrisk_add_test(test_plan_design_store SOURCES test_design_store.cpp LIBS mavrisk_core)
mavrisk_add_test(test_plan_cli SOURCES test_plan_cli.cpp LIBS mavrisk_core)
add_dependencies(test_plan_cli mavrisk)

# Planner tests (core/planning/README.md).
mavrisk_add_test(test_plan_qp SOURCES test_plan_qp.cpp LIBS mavrisk_test_nlopt_qp)
mavrisk_add_test(test_plan_planner SOURCES test_plan_planner.cpp LIBS mavrisk_test_nlopt_qp COST 35)
if(MAVRISK_SANITIZE)
  # Under ASan (about 15x slower) the design procedure runs once per code path: Case 2 and Case 3
  # (RSP and RSP* with several modes) but not Case 1 again, and the thread-count determinism check
  # (three full designs) is left to the release run and the tsan preset. Keeps CI under 30 min.
  set(plan_design_args "casesKeepThePapersOrdering:Case 2: M16" "casesKeepThePapersOrdering:Case 3: M1..M8"
      rspImposesExactlyTheRipViolatedSet allSingleFaultsIntersectedAreFeasible rspStarIteratesUntilClean
      fixedTimeSkipsTheSearches improbableModesAreDropped cancellationStopsTheProcedure)
endif()
mavrisk_add_test(test_plan_design SOURCES test_plan_design.cpp LIBS mavrisk_planning ARGS ${plan_design_args} COST 80)
mavrisk_add_test(test_plan_mission SOURCES test_plan_mission.cpp LIBS mavrisk_planning)
mavrisk_add_test(test_mission_generators SOURCES test_mission_generators.cpp LIBS mavrisk_planning)
mavrisk_add_test(test_plan_design_store SOURCES test_design_store.cpp LIBS mavrisk_project COST 75)
mavrisk_add_test(test_plan_cli SOURCES test_plan_cli.cpp LIBS mavrisk_project COST 45)
add_dependencies(test_plan_cli mavrisk)
mavrisk_add_test(test_plan_flat_wrench SOURCES test_plan_flat_wrench.cpp LIBS mavrisk_planning mavrisk_sim COST 80)
mavrisk_add_test(test_plan_tables SOURCES test_plan_tables.cpp LIBS mavrisk_planning COST 10)
mavrisk_add_test(test_plan_drag SOURCES test_plan_drag.cpp LIBS mavrisk_planning mavrisk_sim COST 10)
mavrisk_add_test(test_contingency SOURCES test_contingency.cpp LIBS mavrisk_project COST 30)
mavrisk_add_test(test_contingency_flight SOURCES test_contingency_flight.cpp LIBS mavrisk_campaign COST 30)
mavrisk_add_test(test_contingency_cli SOURCES test_contingency_cli.cpp COST 40)
add_dependencies(test_contingency_cli mavrisk)
mavrisk_add_test(test_contingency_search SOURCES test_contingency_search.cpp LIBS mavrisk_project COST 40)
mavrisk_add_test(test_require_contingency_cli SOURCES test_require_contingency_cli.cpp LIBS mavrisk_project COST 40)
add_dependencies(test_require_contingency_cli mavrisk)

# Planners (core/planning/README.md): trajectory optimisation of eq. (48), RIP / RCP / RSP, the design procedure.
find_package(Threads REQUIRED)
add_library(mavrisk_planning STATIC
  bspline.cpp
  qp_solver.cpp
  mission.cpp
  mission_generators.cpp
  flat_map.cpp
  plan_model.cpp
  plan_metrics.cpp
  time_search.cpp
  scp.cpp
  design_procedure.cpp
  contingency_search.cpp
  mission_json.cpp
  plan_report.cpp
  design_tables.cpp
  design_store.cpp
  contingency.cpp
  contingency_json.cpp
)
target_link_libraries(mavrisk_planning PUBLIC mavrisk_analysis PRIVATE Threads::Threads)

# Planners (issue 4): trajectory optimisation of eq. (48), RIP / RCP / RSP, design procedure.
target_sources(mavrisk_core PRIVATE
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
  mission_json.cpp
  plan_report.cpp
  design_store.cpp
)

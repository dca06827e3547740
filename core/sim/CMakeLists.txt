# Flight simulation (issue 5): attached to the engine library.
target_sources(mavrisk_core PRIVATE
  plant.cpp
  controller.cpp
  rls.cpp
  reference.cpp
  simulation.cpp
  simulation_json.cpp
  simulation_report.cpp
)

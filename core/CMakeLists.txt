# The Qt-free engine (docs/DESIGN.md), one library per folder, each linking only the ones below it:
#   base/      mavrisk_base      errors, progress and cancel, thread pools, input and output files, JSON fields
#   analysis/  mavrisk_analysis  airframe, actuation, fault analysis, admissible sets, hulls, the paper check
#   planning/  mavrisk_planning  trajectory optimisation and the design procedure
#   sim/       mavrisk_sim       the 6-DOF flight simulation
#   exchange/  mavrisk_exchange  flight-stack and simulator formats
#   search/    mavrisk_search    the layout search
#   optimise/  mavrisk_optimise  the geometry optimiser (NLopt)
#   project/   mavrisk_project   projects, plan flights and stored campaign results
#   campaign/  mavrisk_campaign  fault campaigns flown on a project
add_subdirectory(base)
add_subdirectory(analysis)
add_subdirectory(planning)
add_subdirectory(sim)
add_subdirectory(exchange)
add_subdirectory(search)
add_subdirectory(optimise)
add_subdirectory(project)
add_subdirectory(campaign)

# A project (airframe, mission, planner and simulation blocks, stored results) read and written as
# versioned JSON, the plan flights of its design, and the stored result of a fault campaign (a
# project file holds one, so loading a project parses it).
add_library(mavrisk_project STATIC
  project.cpp
  flight.cpp
  design_requests.cpp
  campaign_result.cpp
  campaign_json.cpp
  contingency_flight.cpp
  contingency_store.cpp
)
target_link_libraries(mavrisk_project PUBLIC mavrisk_analysis mavrisk_planning mavrisk_sim)

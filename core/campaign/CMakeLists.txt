# Fault campaigns (issue 13): many plan flights with faults injected, on a thread pool. A library
# of its own on top of the engine.
find_package(Threads REQUIRED)
add_library(mavrisk_campaign STATIC
  campaign.cpp
  campaign_json.cpp
)
target_include_directories(mavrisk_campaign PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(mavrisk_campaign PUBLIC mavrisk_core mavrisk_options PRIVATE Threads::Threads)

# Layout search (docs/engine.md): spin strings x geometry grid scored by the fault analysis, on a
# thread pool. A library of its own on the analysis layer (no planner, no simulation).
find_package(Threads REQUIRED)
add_library(mavrisk_search STATIC
  layout_search.cpp
  search_json.cpp
)
target_include_directories(mavrisk_search PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(mavrisk_search PUBLIC mavrisk_analysis PRIVATE Threads::Threads)

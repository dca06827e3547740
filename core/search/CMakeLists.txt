# Layout search (issue 16, item 4): spin strings x geometry grid scored by the fault analysis, on a
# thread pool. Attached to the engine library.
find_package(Threads REQUIRED)
target_sources(mavrisk_core PRIVATE
  layout_search.cpp
  search_json.cpp
)
target_link_libraries(mavrisk_core PRIVATE Threads::Threads)

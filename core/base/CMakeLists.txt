# What every part of the engine uses: typed errors, the progress/cancel interface, thread pools,
# bounded input files, atomic output files, checked JSON fields and the streaming JSON writer.
find_package(Threads REQUIRED)
add_library(mavrisk_base STATIC
  parallel.cpp
  input_files.cpp
  output_files.cpp
  table.cpp
  json_writer.cpp
)
target_include_directories(mavrisk_base PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(mavrisk_base PUBLIC nlohmann_json::nlohmann_json mavrisk_options PRIVATE Threads::Threads)
target_compile_definitions(mavrisk_base PUBLIC MAVRISK_VERSION="${PROJECT_VERSION}")

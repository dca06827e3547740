# The studio's model, no widgets: the Document (the open project, its QUndoStack, the latest
# analyses), the undo commands, typed background jobs and autosave. Qt Core/Gui only.
find_package(Qt6 REQUIRED COMPONENTS Core Gui Concurrent)

add_library(mavrisk_document STATIC
  document.cpp
  commands.cpp
  background_job.cpp
  autosave.cpp
  messages.cpp
)
target_include_directories(mavrisk_document PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(mavrisk_document PUBLIC mavrisk_core mavrisk_options Qt6::Core Qt6::Gui Qt6::Concurrent)

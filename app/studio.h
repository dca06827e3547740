#pragma once
// Entry point of the GUI: creates the QApplication and the main window.
namespace mavrisk {
// argv[1], when present, is a project file to open; otherwise the bundled default project
// (projectsDir/octo-ppnnppnn.json).
int runStudio(int argc, char** argv, const char* projectsDir);
}  // namespace mavrisk

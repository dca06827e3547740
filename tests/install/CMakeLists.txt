# `cmake --install` into a temporary prefix and the installed binary run from outside the trees.
mavrisk_add_test(test_install SOURCES test_install.cpp GL LABELS install)
target_compile_definitions(test_install PRIVATE MAVRISK_CMAKE_COMMAND="${CMAKE_COMMAND}")
add_dependencies(test_install mavrisk)

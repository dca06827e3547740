# The mavrisk Python module (docs/python.md): pybind11 over the Qt-free engine. The build tree's
# package folder is ${CMAKE_CURRENT_BINARY_DIR} (PYTHONPATH=build/release/python).
#
# The interpreter is Debian's /usr/bin/python3 when it exists (its numpy, pytest and matplotlib
# come from apt); another one is chosen with -DPython_EXECUTABLE=/path/to/python3.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter the mavrisk module is built for")
endif()
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG REQUIRED)

# A shared module links the static engine libraries: they are compiled position-independent.
foreach(lib mavrisk_base mavrisk_analysis mavrisk_planning mavrisk_sim mavrisk_project mavrisk_campaign
            mavrisk_search)
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endforeach()

# NO_EXTRAS: no link-time optimisation (the engine libraries are not LTO objects) and no stripping.
pybind11_add_module(_mavrisk MODULE NO_EXTRAS mavrisk_module.cpp)
target_link_libraries(_mavrisk PRIVATE mavrisk_campaign mavrisk_search mavrisk_project mavrisk_options)
set_target_properties(_mavrisk PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/mavrisk"
                                          UNITY_BUILD OFF AUTOMOC OFF AUTORCC OFF)

# The package beside the extension: the pure-Python part and the typed stub.
set(mavrisk_python_files mavrisk/__init__.py mavrisk/_mavrisk.pyi mavrisk/py.typed)
foreach(file IN LISTS mavrisk_python_files)
  configure_file(${file} "${CMAKE_CURRENT_BINARY_DIR}/${file}" COPYONLY)
endforeach()

# cmake --install puts the package into PREFIX/lib/python3.X/dist-packages/mavrisk (Debian's
# interpreter searches that folder of /usr/local; another prefix is put on PYTHONPATH). Component
# `python`: `cmake --install build/release --component python` installs the package alone.
set(MAVRISK_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where cmake --install puts the mavrisk package, relative to the prefix")
install(TARGETS _mavrisk LIBRARY DESTINATION "${MAVRISK_PYTHON_INSTALL_DIR}/mavrisk" COMPONENT python)
install(FILES ${mavrisk_python_files} DESTINATION "${MAVRISK_PYTHON_INSTALL_DIR}/mavrisk" COMPONENT python)

# For the pytest runs (tests/python): this interpreter, this package folder.
set(MAVRISK_PYTHON_EXECUTABLE "${Python_EXECUTABLE}" CACHE INTERNAL "")
set(MAVRISK_PYTHON_MODULE_DIR "${CMAKE_CURRENT_BINARY_DIR}" CACHE INTERNAL "")

# The module's guide with its example and figure, beside the other documents.
install(FILES "${PROJECT_SOURCE_DIR}/docs/python.md" DESTINATION share/doc/mavrisk)
install(FILES "${PROJECT_SOURCE_DIR}/docs/examples/hexacopter_study.py" DESTINATION share/doc/mavrisk/examples)
install(FILES "${PROJECT_SOURCE_DIR}/docs/figures/hexacopter-study.png" DESTINATION share/doc/mavrisk/figures)

# pytest files run by the interpreter the module is built for, one CTest test per file (test_python_*).
# The module is found in the build tree; the CLI the results are compared with through MAVRISK_CLI.
set(python_tests test_python_project test_python_analysis test_python_flight test_python_calls test_python_package)
foreach(name IN LISTS python_tests)
  add_test(NAME ${name} COMMAND "${MAVRISK_PYTHON_EXECUTABLE}" -m pytest -q -p no:cacheprovider
                                "${CMAKE_CURRENT_SOURCE_DIR}/${name}.py")
  set_tests_properties(${name} PROPERTIES LABELS python ENVIRONMENT
    "PYTHONPATH=${MAVRISK_PYTHON_MODULE_DIR};MAVRISK_SOURCE_DIR=${PROJECT_SOURCE_DIR};MAVRISK_BINARY_DIR=${PROJECT_BINARY_DIR};MAVRISK_CLI=$<TARGET_FILE:mavrisk>;PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg")
endforeach()
# Its GIL test times two threads against one: it needs both cores, so no other test runs beside it.
set_tests_properties(test_python_calls PROPERTIES RUN_SERIAL ON)

# The Python module usvbench (docs/python.md): the compiled part _usvbench and
# the package usvbench/ around it. In the build tree the package is
# BUILD/python/usvbench (PYTHONPATH=BUILD/python), its .py files links into the
# source tree; installed it is PREFIX/${USVBENCH_PYTHON_INSTALL_DIR}/usvbench.
set(USVBENCH_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where the package usvbench is installed, relative to the prefix (Debian's folder for /usr/bin/python3)")
set(USV_PY_BUILD_DIR ${PROJECT_BINARY_DIR}/python)

pybind11_add_module(_usvbench MODULE NO_EXTRAS module.cpp py_controller.cpp array_recorder.cpp host_signals.cpp
                    pursuit_law.cpp py_plugins.cpp)
target_link_libraries(_usvbench PRIVATE usvbench_cli)
target_compile_options(_usvbench PRIVATE ${USV_WARNINGS})
# The bindings, the plug-in loader and the signal handling are cold code (USV_COLD_FLAGS,
# CMakeLists.txt); the Python controller's adapter, its C++ twin and the recorder keep -O3.
set_source_files_properties(module.cpp py_plugins.cpp host_signals.cpp PROPERTIES COMPILE_OPTIONS "${USV_COLD_FLAGS}")
set_target_properties(_usvbench PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${USV_PY_BUILD_DIR}/usvbench)

set(USV_PY_FILES __init__.py _tables.py)
file(MAKE_DIRECTORY ${USV_PY_BUILD_DIR}/usvbench)
foreach(f IN LISTS USV_PY_FILES)
  file(REMOVE ${USV_PY_BUILD_DIR}/usvbench/${f})
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/usvbench/${f} ${USV_PY_BUILD_DIR}/usvbench/${f} SYMBOLIC)
endforeach()

install(TARGETS _usvbench LIBRARY DESTINATION ${USVBENCH_PYTHON_INSTALL_DIR}/usvbench COMPONENT python)
list(TRANSFORM USV_PY_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/usvbench/ OUTPUT_VARIABLE USV_PY_SOURCES)
install(FILES ${USV_PY_SOURCES} DESTINATION ${USVBENCH_PYTHON_INSTALL_DIR}/usvbench COMPONENT python)

if(USVBENCH_BUILD_TESTS)
  # pytest on the build tree's package; the CLI binary for the bit-for-bit comparisons.
  add_test(NAME Python.Pytest
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  # The plug-ins of tests/CMakeLists.txt (los_pid_plugin, test_plugin_N) for test_plugins.py.
  set(USV_PY_PLUGIN_ENV)
  if(TARGET los_pid_plugin)
    set(USV_PY_PLUGIN_ENV ";USVBENCH_TEST_PLUGIN_DIR=$<TARGET_FILE_DIR:los_pid_plugin>")
  endif()
  set_tests_properties(Python.Pytest PROPERTIES TIMEOUT 900 LABELS python
                       ENVIRONMENT "PYTHONPATH=${USV_PY_BUILD_DIR};USVBENCH_TEST_CLI=$<TARGET_FILE:usvbench>;USVBENCH_TEST_SOURCE_DIR=${PROJECT_SOURCE_DIR};USVBENCH_TEST_BUILD_DIR=${PROJECT_BINARY_DIR}${USV_PY_PLUGIN_ENV}")
endif()

# The Python module, `import multigrain`: pybind11 (Debian's python3-pybind11) over the same
# static libraries, built beside them (build/python/multigrain, importable with PYTHONPATH or
# installed by scripts/install_python.sh). Its tests: pytest, python/tests.
# Debian's interpreter (where apt puts NumPy, matplotlib and pytest), unless one is given.
if(NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 CONFIG REQUIRED)
# NO_EXTRAS: no link-time optimisation of the binding (minutes of build for a thin layer).
pybind11_add_module(_multigrain NO_EXTRAS src/module.cpp)
target_link_libraries(_multigrain PRIVATE multigrain::analytic multigrain::readers
  multigrain::check multigrain::studies $<BUILD_INTERFACE:multigrain_flags>)
# pybind11's own headers are not ours: no warnings-as-errors from them.
target_include_directories(_multigrain SYSTEM PRIVATE ${pybind11_INCLUDE_DIRS})
set(package_dir ${CMAKE_BINARY_DIR}/python/multigrain)
set_target_properties(_multigrain PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})
# The Python half, copied at build time so that an edit reaches build/python.
add_custom_command(OUTPUT ${package_dir}/__init__.py
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/multigrain/__init__.py
    ${package_dir}/__init__.py
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/multigrain/__init__.py)
add_custom_target(multigrain_python_package ALL DEPENDS ${package_dir}/__init__.py)
configure_file(pyproject.toml.in ${CMAKE_BINARY_DIR}/python/pyproject.toml @ONLY)

add_test(NAME python_pytest COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
  ${CMAKE_CURRENT_SOURCE_DIR}/tests)
set_tests_properties(python_pytest PROPERTIES LABELS "python;unit"
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;MULTIGRAIN=$<TARGET_FILE:multigrain>;MULTIGRAIN_FIXTURES=${PROJECT_SOURCE_DIR}/verification/fixtures")

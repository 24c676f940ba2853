# The pytest suites of the mgcd Python module (label "python"), one ctest test per file so that
# `ctest -j` spreads them, run with the interpreter the module is built for on the build tree's
# package (PYTHONPATH=<build>/python). The app binaries they compare against, and what the
# install test needs, come in through the environment.
if(NOT TARGET mgcd_python)
  return()
endif()
set(mgcd_pytest_env
  "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
  "PYTHONDONTWRITEBYTECODE=1"
  "MGCD_CMAKE=${CMAKE_COMMAND}"
  "MGCD_BUILD_DIR=${PROJECT_BINARY_DIR}")
foreach(app IN ITEMS detect boxes pack)
  if(TARGET mgcd-${app})
    string(TOUPPER ${app} up)
    list(APPEND mgcd_pytest_env "MGCD_${up}_EXE=$<TARGET_FILE:mgcd-${app}>")
  endif()
endforeach()
foreach(suite IN ITEMS arrays detect errors install series simulation threads)
  add_test(NAME python.${suite}
    COMMAND ${MGCD_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
            ${CMAKE_CURRENT_SOURCE_DIR}/test_${suite}.py
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python.${suite} PROPERTIES LABELS "python" TIMEOUT 300
    ENVIRONMENT "${mgcd_pytest_env}")
endforeach()

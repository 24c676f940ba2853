# The pytest suites of the mgcd Python module (label "python"), run with Debian's interpreter on
# the build tree's package (PYTHONPATH=<build>/python). The app binaries they compare against
# come in through the environment.
if(NOT TARGET mgcd_python)
  return()
endif()
set(mgcd_pytest_env
  "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
  "PYTHONDONTWRITEBYTECODE=1"
  "MGCD_DETECT_EXE=$<TARGET_FILE:mgcd-detect>"
  "MGCD_BOXES_EXE=$<TARGET_FILE:mgcd-boxes>"
  "MGCD_PACK_EXE=$<TARGET_FILE:mgcd-pack>")
add_test(NAME python.pytest
  COMMAND ${MGCD_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(python.pytest PROPERTIES LABELS "python" TIMEOUT 300
  ENVIRONMENT "${mgcd_pytest_env}")

# Checks of the repository itself (label "repo", fast): no function of the library or the
# programs longer than ~120 lines, and every file, option and section a document or comment
# names exists.
find_program(MGCD_REPO_PYTHON3 NAMES python3)
if(NOT MGCD_REPO_PYTHON3)
  message(STATUS "tests/repo: no python3, the repository checks are skipped")
  return()
endif()
add_test(NAME repo.function_size
  COMMAND ${MGCD_REPO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/function_size.py ${PROJECT_SOURCE_DIR}
          --max-lines 120)
set_tests_properties(repo.function_size PROPERTIES LABELS "repo")

# The programs whose --help lists the options a document or comment may name. A build without
# them (the core-only sanitizer presets) cannot tell a missing option from an unbuilt program:
# the check runs where they are all built (release, debug, serial).
set(MGCD_REPO_PROGRAMS ${PROJECT_SOURCE_DIR}/apps/mgcd-sweep/mgcd-sweep.py)
set(MGCD_REPO_ALL_PROGRAMS TRUE)
foreach(app mgcd-pack mgcd-detect mgcd-boxes mgcd-bench mgcd-bench-kernels)
  if(TARGET ${app})
    list(APPEND MGCD_REPO_PROGRAMS $<TARGET_FILE:${app}>)
  else()
    set(MGCD_REPO_ALL_PROGRAMS FALSE)
  endif()
endforeach()
if(NOT MGCD_REPO_ALL_PROGRAMS)
  message(STATUS "tests/repo: not every program is built here, repo.references is left out")
  return()
endif()
add_test(NAME repo.references
  COMMAND ${MGCD_REPO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/references.py ${PROJECT_SOURCE_DIR}
          --help-of ${MGCD_REPO_PROGRAMS})
set_tests_properties(repo.references PROPERTIES LABELS "repo")

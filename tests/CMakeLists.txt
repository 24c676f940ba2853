find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# One executable per folder of the library, tests mirror core/, dem/, io/, apps/; repo/ checks
# the repository itself (function sizes, references).
add_subdirectory(core)
add_subdirectory(repo)
if(NOT MGCD_CORE_ONLY)
  foreach(dir dem io apps)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
      add_subdirectory(${dir})
    endif()
  endforeach()
  if(MGCD_MPI)
    add_subdirectory(dist)
  endif()
endif()

# The Python module's pytest suites live beside it (python/tests/); registered here, where
# testing is enabled.
if(MGCD_BUILD_PYTHON AND NOT MGCD_CORE_ONLY)
  add_subdirectory(${PROJECT_SOURCE_DIR}/python/tests ${CMAKE_CURRENT_BINARY_DIR}/python)
endif()

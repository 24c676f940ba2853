find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# One executable per folder of the library, tests mirror core/, dem/, io/, apps/.
add_subdirectory(core)
if(NOT MGCD_CORE_ONLY)
  foreach(dir dem io apps)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
      add_subdirectory(${dir})
    endif()
  endforeach()
endif()

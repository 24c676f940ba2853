# io/ holds two libraries, one above the other:
#   mgcd::formats  the detector's files: boxes and pairs as CSV or .npy, the domain line, the stats
#                  JSON of mgcd-detect, atomic writes. Only mgcd::core below it (no dem, Eigen or
#                  VTK): mgcd-detect, mgcd-boxes, mgcd-bench and the Python module link this.
#   mgcd::io       the DEM's run files: TOML scenarios, initial-state files (CSV, LAMMPS data),
#                  ParaView series (VTK), checkpoints. mgcd::formats and mgcd::dem below it.
# Both share io/include/mgcd/io (headers keep their names) and io/src's private helpers.
find_package(nlohmann_json 3.2 CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)
find_package(tomlplusplus CONFIG REQUIRED)

add_library(mgcd_formats
  src/atomic_file.cpp
  src/csv.cpp
  src/csv_rows.cpp
  src/detect_report.cpp
  src/domain_text.cpp
  src/file_read.cpp
  src/files.cpp
  src/npy.cpp
  src/npy_header.cpp
  src/pair_order.cpp
)
add_library(mgcd::formats ALIAS mgcd_formats)
set_target_properties(mgcd_formats PROPERTIES EXPORT_NAME formats OUTPUT_NAME mgcd_formats)
target_include_directories(mgcd_formats
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(mgcd_formats PUBLIC cxx_std_20)
# nlohmann_json is header-only and used only inside detect_report.cpp: wrapping it in
# BUILD_INTERFACE keeps it out of the exported link interface, so consumers of the installed
# library need not find it.
target_link_libraries(mgcd_formats
  PUBLIC mgcd::core
  PRIVATE mgcd_warnings mgcd_fp fmt::fmt $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)

add_library(mgcd_io
  src/checkpoint.cpp
  src/initial_files.cpp
  src/scenario.cpp
  src/scenario_build.cpp
  src/scenario_format.cpp
  src/scenario_reader.cpp
  src/vtk_frame.cpp
  src/vtk_series.cpp
  src/xxh64.cpp
)
add_library(mgcd::io ALIAS mgcd_io)
set_target_properties(mgcd_io PROPERTIES EXPORT_NAME io OUTPUT_NAME mgcd_io)
target_include_directories(mgcd_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(mgcd_io PUBLIC cxx_std_20)
target_link_libraries(mgcd_io
  PUBLIC mgcd::formats mgcd::dem
  PRIVATE mgcd_warnings mgcd_fp fmt::fmt $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
# ParaView frames and checkpoints (vtk_series.hpp, checkpoint.hpp) speak dem's types. VTK is
# used by vtk_frame.cpp only (no public header names a VTK type); its headers come in as SYSTEM
# includes through the imported targets, and BUILD_INTERFACE keeps it out of the exported link
# interface, like nlohmann_json above.
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
# A static library carries its private link dependencies into the export (as LINK_ONLY):
# cmake/mgcdConfig.cmake.in finds VTK, toml++ and fmt again for consumers.
target_link_libraries(mgcd_io PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
# Scenarios (scenario.hpp) and initial-state files speak dem's types; toml++ stays inside.
target_link_libraries(mgcd_io PRIVATE tomlplusplus::tomlplusplus)
# The checkpoint's checksum is libxxhash's XXH64 in its header-only mode (src/xxh64.cpp): only
# the header is needed, here and by nobody downstream. GCC 12 warns falsely on its inlined tail
# reads (-Warray-bounds), so that one file goes without the warning.
find_path(MGCD_XXHASH_INCLUDE xxhash.h REQUIRED)
target_include_directories(mgcd_io SYSTEM PRIVATE ${MGCD_XXHASH_INCLUDE})
set_source_files_properties(src/xxh64.cpp PROPERTIES COMPILE_OPTIONS "-Wno-array-bounds")

install(TARGETS mgcd_formats mgcd_io EXPORT mgcdTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/mgcd DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

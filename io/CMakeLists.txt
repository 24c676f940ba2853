# mgcd::io — files in and out: boxes and pairs as CSV or .npy, atomic writes, the stats JSON of
# mgcd-detect. (Scenarios, VTK output and checkpoints join it with the DEM.)
find_package(nlohmann_json 3.2 CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)
find_package(tomlplusplus CONFIG REQUIRED)

add_library(mgcd_io
  src/atomic_file.cpp
  src/checkpoint.cpp
  src/csv.cpp
  src/csv_rows.cpp
  src/detect_report.cpp
  src/domain_text.cpp
  src/file_read.cpp
  src/files.cpp
  src/initial_files.cpp
  src/npy.cpp
  src/npy_header.cpp
  src/pair_order.cpp
  src/scenario.cpp
  src/scenario_build.cpp
  src/scenario_reader.cpp
  src/vtk_frame.cpp
  src/vtk_series.cpp
)
add_library(mgcd::io ALIAS mgcd_io)
set_target_properties(mgcd_io PROPERTIES EXPORT_NAME io OUTPUT_NAME mgcd_io)
target_include_directories(mgcd_io
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(mgcd_io PUBLIC cxx_std_20)
# nlohmann_json is header-only and used only inside detect_report.cpp: wrapping it in
# BUILD_INTERFACE keeps it out of the exported link interface, so consumers of the installed
# mgcd::io need not find it.
target_link_libraries(mgcd_io
  PUBLIC mgcd::core
  PRIVATE mgcd_warnings mgcd_fp fmt::fmt $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
# ParaView frames and checkpoints (vtk_series.hpp, checkpoint.hpp) speak dem's types. VTK is
# used by vtk_frame.cpp only (no public header names a VTK type); its headers come in as SYSTEM
# includes through the imported targets, and BUILD_INTERFACE keeps it out of the exported link
# interface, like nlohmann_json above.
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
# A static library carries its private link dependencies into the export (as LINK_ONLY):
# cmake/mgcdConfig.cmake.in finds VTK, toml++ and fmt again for consumers.
target_link_libraries(mgcd_io PUBLIC mgcd::dem PRIVATE VTK::CommonCore VTK::CommonDataModel
  VTK::IOXML)
# Scenarios (scenario.hpp) and initial-state files speak dem's types; toml++ stays inside.
target_link_libraries(mgcd_io PUBLIC mgcd::dem PRIVATE tomlplusplus::tomlplusplus)

install(TARGETS mgcd_io EXPORT mgcdTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/mgcd DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

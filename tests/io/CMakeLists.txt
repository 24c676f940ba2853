find_package(nlohmann_json 3.2 CONFIG REQUIRED)
add_executable(mgcd_io_tests
  test_atomic_file.cpp
  test_checkpoint.cpp
  test_csv.cpp
  test_detect_report.cpp
  test_domain_text.cpp
  test_files.cpp
  test_npy.cpp
  test_scenario.cpp
  test_scenario_files.cpp
  test_scenario_format.cpp
  test_vtk_pieces.cpp
  test_vtk_series.cpp
)
target_link_libraries(mgcd_io_tests PRIVATE mgcd::io mgcd_warnings nlohmann_json::nlohmann_json
  GTest::gtest_main)
gtest_discover_tests(mgcd_io_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "io")
# The ParaView tests read the files back with VTK's own readers and XML parser.
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOXMLParser IOImage)
target_link_libraries(mgcd_io_tests PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML
  VTK::IOXMLParser)
# The ParaView render check (label "paraview"): apps/paraview/render_run.py under
# `xvfb-run -a pvbatch` on a tiny series; exit 77 = skipped where ParaView is absent.
set(MGCD_PARAVIEW_PYTHONPATH "/opt/mgcd/paraview-python/usr/lib/python3/dist-packages" CACHE PATH
  "ParaView's Python modules where python3-paraview cannot be installed (.ci/install-deps --paraview)")
add_executable(mgcd_paraview_render_check test_vtk_render.cpp)
target_compile_definitions(mgcd_paraview_render_check
  PRIVATE "MGCD_PARAVIEW_PYTHONPATH=\"${MGCD_PARAVIEW_PYTHONPATH}\"")
target_link_libraries(mgcd_paraview_render_check PRIVATE mgcd::io mgcd_warnings VTK::CommonCore
  VTK::CommonDataModel VTK::IOImage)
add_test(NAME paraview.render_run
  COMMAND mgcd_paraview_render_check ${PROJECT_SOURCE_DIR}/apps/paraview/render_run.py
          ${CMAKE_CURRENT_BINARY_DIR}/paraview-check)
set_tests_properties(paraview.render_run PROPERTIES LABELS "paraview" SKIP_RETURN_CODE 77
  TIMEOUT 300)
# Development benchmark (not a test): seconds and bytes of one frame of N particles.
add_executable(mgcd_vtk_frame_cost test_vtk_frame_cost.cpp)
target_link_libraries(mgcd_vtk_frame_cost PRIVATE mgcd::io mgcd_warnings)
# The shipped scenarios of mgcd-pack parse and say what their comments say.
target_compile_definitions(mgcd_io_tests PRIVATE
  MGCD_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/apps/mgcd-pack/scenarios")
# Files written by earlier builds that this one must still read (data/README.md).
target_compile_definitions(mgcd_io_tests PRIVATE MGCD_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

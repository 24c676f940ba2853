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
  test_vtk_series.cpp
)
target_link_libraries(mgcd_io_tests PRIVATE mgcd::io mgcd_warnings nlohmann_json::nlohmann_json
  GTest::gtest_main)
gtest_discover_tests(mgcd_io_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "io")
# The ParaView tests read the files back with VTK's own readers and XML parser.
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOXMLParser)
target_link_libraries(mgcd_io_tests PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML
  VTK::IOXMLParser)
# The shipped scenarios of mgcd-pack parse and say what their comments say.
target_compile_definitions(mgcd_io_tests PRIVATE
  MGCD_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/apps/mgcd-pack/scenarios")

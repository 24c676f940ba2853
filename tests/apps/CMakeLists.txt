# End-to-end tests of the command-line programs: they run the built binaries, whose paths come
# in as compile definitions, each test in a fresh temporary folder.
if(NOT TARGET mgcd-detect OR NOT TARGET mgcd-boxes)
  return()  # apps not built (MGCD_BUILD_APPS=OFF)
endif()
find_package(nlohmann_json 3.2 CONFIG REQUIRED)
add_executable(mgcd_apps_tests
  test_mgcd_boxes.cpp
  test_mgcd_detect.cpp
  test_mgcd_detect_errors.cpp
)
target_include_directories(mgcd_apps_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../io)
target_link_libraries(mgcd_apps_tests PRIVATE mgcd::formats mgcd_warnings
  nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(mgcd_apps_tests PRIVATE
  MGCD_DETECT_EXE="$<TARGET_FILE:mgcd-detect>"
  MGCD_BOXES_EXE="$<TARGET_FILE:mgcd-boxes>"
  MGCD_VERSION="${PROJECT_VERSION}")
add_dependencies(mgcd_apps_tests mgcd-detect mgcd-boxes)
gtest_discover_tests(mgcd_apps_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "apps")

# The detector's programs link core and the file formats only: no dem, Eigen or VTK in them.
foreach(app mgcd-detect mgcd-boxes mgcd-bench)
  if(TARGET ${app})
    add_test(NAME apps.${app}_links_no_dem
      COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${app}> -P ${CMAKE_CURRENT_SOURCE_DIR}/link_deps.cmake)
    set_tests_properties(apps.${app}_links_no_dem PROPERTIES LABELS "apps")
  endif()
endforeach()

# mgcd-pack end to end: scenarios, run folders, signals, resume (tests/apps/test_mgcd_pack*).
if(TARGET mgcd-pack)
  add_executable(mgcd_pack_tests
    test_mgcd_pack.cpp
    test_mgcd_pack_errors.cpp
    test_mgcd_pack_creep.cpp
    test_mgcd_pack_extend.cpp
    test_mgcd_pack_signals.cpp
    ${PROJECT_SOURCE_DIR}/apps/mgcd-pack/creep.cpp  # the creep rule, tested on its own too
  )
  target_include_directories(mgcd_pack_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../io
    ${PROJECT_SOURCE_DIR}/apps/mgcd-pack)
  target_link_libraries(mgcd_pack_tests PRIVATE mgcd::io mgcd_warnings nlohmann_json::nlohmann_json
    GTest::gtest_main)
  target_compile_definitions(mgcd_pack_tests PRIVATE
    MGCD_PACK_EXE="$<TARGET_FILE:mgcd-pack>"
    MGCD_VERSION="${PROJECT_VERSION}")
  add_dependencies(mgcd_pack_tests mgcd-pack)
  gtest_discover_tests(mgcd_pack_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "apps")
endif()

# mgcd-sweep (a Python script: needs Python >= 3.11 for tomllib, which Debian bookworm's
# /usr/bin/python3 is; a pyenv shim first on PATH may lack matplotlib): the runner end to end,
# and the slow packing regression (a reduced packing through the runner, its density band and
# the friction effect; label "slow").
find_program(MGCD_SYSTEM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(TARGET mgcd-pack AND MGCD_SYSTEM_PYTHON3)
  set(MGCD_SWEEP_SCRIPT ${PROJECT_SOURCE_DIR}/apps/mgcd-sweep/mgcd-sweep.py)
  add_test(NAME apps.mgcd_sweep
    COMMAND ${MGCD_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_mgcd_sweep.py
            ${MGCD_SWEEP_SCRIPT} $<TARGET_FILE:mgcd-pack>)
  set_tests_properties(apps.mgcd_sweep PROPERTIES LABELS "apps" TIMEOUT 600)
  # The sweep-file reader on 2,000 random and mutated sweep files (the Python counterpart of
  # tests/fuzz): a clear error naming the file or a scenario that round-trips, never a traceback.
  add_test(NAME apps.sweep_files_fuzz
    COMMAND ${MGCD_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep_files_fuzz.py
            ${MGCD_SWEEP_SCRIPT} --cases 2000)
  set_tests_properties(apps.sweep_files_fuzz PROPERTIES LABELS "apps" TIMEOUT 300)
  add_test(NAME apps.packing_regression
    COMMAND ${MGCD_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_packing_slow.py
            ${MGCD_SWEEP_SCRIPT} $<TARGET_FILE:mgcd-pack>)
  set_tests_properties(apps.packing_regression PROPERTIES LABELS "apps;slow" TIMEOUT 1800)
  # Reliability (docs/reliability.md): 20 SIGKILLs at chosen moments, each resumed, ending
  # bitwise where the uninterrupted run ends; and a full disk (RLIMIT_FSIZE, and a tmpfs where
  # one can be mounted) stopping the run with its error and an intact last checkpoint.
  add_test(NAME apps.soak_kill_resume
    COMMAND ${MGCD_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/soak_kill_resume.py
            $<TARGET_FILE:mgcd-pack> --kills 20)
  add_test(NAME apps.full_disk
    COMMAND ${MGCD_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/full_disk.py $<TARGET_FILE:mgcd-pack>)
  set_tests_properties(apps.soak_kill_resume apps.full_disk PROPERTIES LABELS "apps;soak"
    TIMEOUT 600)
  # mgcd-pack under mpirun (label "mpi"; where dist/ is built): 2 and 3 ranks end where one
  # process ends (summary, history, frames as .pvtu pieces), a SIGTERM on one rank stops every
  # rank with a checkpoint that resumes on 3 ranks and on one process, SIGINT to mpirun, a
  # SIGKILL of one rank ends the job and keeps the last checkpoint, and errors on one rank stop
  # every rank with one message.
  if(TARGET mgcd_dist AND MPIEXEC_EXECUTABLE)
    add_test(NAME apps.mgcd_pack_mpi
      COMMAND ${MGCD_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_mgcd_pack_mpi.py
              $<TARGET_FILE:mgcd-pack> ${MPIEXEC_EXECUTABLE})
    set_tests_properties(apps.mgcd_pack_mpi PROPERTIES LABELS "apps;mpi" TIMEOUT 900
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  endif()
endif()

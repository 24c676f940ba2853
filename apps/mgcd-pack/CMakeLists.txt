# mgcd-pack: the packing app (TOML scenario in; ParaView series, checkpoints, summary.json out).
find_package(spdlog CONFIG REQUIRED)
find_package(nlohmann_json 3.2 CONFIG REQUIRED)
add_executable(mgcd-pack
  creep.cpp
  history.cpp
  main.cpp
  pack_engine.cpp
  pack_options.cpp
  pack_run.cpp
  progress.cpp
  signals.cpp
  summary.cpp
  tune_threads.cpp
)
target_link_libraries(mgcd-pack PRIVATE mgcd_app_common mgcd::io spdlog::spdlog
  nlohmann_json::nlohmann_json)
# Runs over MPI ranks where dist/ is built (MGCD_MPI); without it --decomposition is refused.
if(TARGET mgcd_dist)
  target_sources(mgcd-pack PRIVATE pack_ranks.cpp)
  target_link_libraries(mgcd-pack PRIVATE mgcd::dist)
  target_compile_definitions(mgcd-pack PRIVATE MGCD_HAVE_MPI=1)
else()
  target_compile_definitions(mgcd-pack PRIVATE MGCD_HAVE_MPI=0)
endif()
install(TARGETS mgcd-pack RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The README's run command: the default scenario (a few thousand spheres, about a minute on two
# cores) into runs/default/, replacing an earlier run there.
set(MGCD_PACK_DEFAULT_DIR ${CMAKE_SOURCE_DIR}/runs/default)
add_custom_target(run-default
  COMMAND $<TARGET_FILE:mgcd-pack> ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/default.toml
          --out ${MGCD_PACK_DEFAULT_DIR} --force
  DEPENDS mgcd-pack
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  COMMENT "mgcd-pack scenarios/default.toml -> runs/default/ (open runs/default/series.pvd in ParaView)"
  USES_TERMINAL
  VERBATIM)

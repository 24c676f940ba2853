# mgcd::dem — particles, contact model, wall, integrator, neighbour lists with history, packing
# measures. Depends on mgcd::core (the detector, the parallel layer); knows no files.
find_package(Eigen3 CONFIG REQUIRED)
add_library(mgcd_dem
  src/bed_density.cpp
  src/cross_pairs.cpp
  src/cut_choice.cpp
  src/forces.cpp
  src/halo.cpp
  src/initial_state.cpp
  src/integrator.cpp
  src/measures.cpp
  src/morton_split.cpp
  src/neighbor_list.cpp
  src/owned_tally.cpp
  src/pair_forces.cpp
  src/piece_forces.cpp
  src/pieces.cpp
  src/params.cpp
  src/particle_store.cpp
  src/reorder.cpp
  src/simulation.cpp
  src/stability.cpp
  src/state_hash.cpp
  src/step_profile.cpp
)
add_library(mgcd::dem ALIAS mgcd_dem)
set_target_properties(mgcd_dem PROPERTIES EXPORT_NAME dem OUTPUT_NAME mgcd_dem)
target_include_directories(mgcd_dem
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(mgcd_dem PUBLIC cxx_std_20)
target_link_libraries(mgcd_dem PUBLIC mgcd::core Eigen3::Eigen PRIVATE mgcd_warnings mgcd_fp)
# sqrt never sets errno here (arguments are squared norms): lets it compile to one instruction.
# Values are unchanged, so determinism is not affected.
target_compile_options(mgcd_dem PRIVATE -fno-math-errno)
# The pair kernel's functions and loops start on 64-byte boundaries, wherever the link puts the
# file: its speed moved by 6 % (M late, one thread) with an unrelated change elsewhere in the
# library, and back with this.
set_source_files_properties(src/pair_forces.cpp PROPERTIES COMPILE_OPTIONS
  "-falign-functions=64;-falign-loops=32")

install(TARGETS mgcd_dem EXPORT mgcdTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/mgcd DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

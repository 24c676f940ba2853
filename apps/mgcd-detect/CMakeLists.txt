add_executable(mgcd-detect main.cpp detect_options.cpp)
target_link_libraries(mgcd-detect PRIVATE mgcd_app_common)
install(TARGETS mgcd-detect RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

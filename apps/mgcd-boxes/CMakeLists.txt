add_executable(mgcd-boxes main.cpp)
target_link_libraries(mgcd-boxes PRIVATE mgcd_app_common)
install(TARGETS mgcd-boxes RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

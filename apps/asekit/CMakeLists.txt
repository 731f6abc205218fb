add_executable(asekit_cli main.cpp cli_common.cpp cmd_info.cpp cmd_mesh.cpp cmd_sample.cpp)
set_target_properties(asekit_cli PROPERTIES OUTPUT_NAME asekit)
target_link_libraries(asekit_cli PRIVATE asekit_core asekit_ase asekit_scene asekit_anim
                      fmt::fmt CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(asekit_cli PRIVATE ASEKIT_VERSION="${PROJECT_VERSION}")
asekit_warnings(asekit_cli)
install(TARGETS asekit_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

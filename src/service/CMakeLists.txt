# The control socket of service mode: the protocol (pure), the server (its own non-RT thread),
# the seam the daemon implements (CommandHandler), and the client jointctl uses.
add_library(jointd_service
  protocol.cpp
  command_handler.cpp
  control_server.cpp
  control_client.cpp
)
target_include_directories(jointd_service PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(jointd_service PUBLIC jointd_core nlohmann_json::nlohmann_json PRIVATE spdlog::spdlog jointd_warnings)

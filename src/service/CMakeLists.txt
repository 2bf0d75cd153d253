# The control socket of service mode. jointd_protocol: the protocol (pure) and the client, all
# jointctl links. jointd_service: the server (its own non-RT thread, configured by the config's
# service: block) and the seam the daemon implements (CommandHandler).
add_library(jointd_protocol
  protocol.cpp
  control_client.cpp
  drive_text.cpp
)
# What it includes from below (model/joint_array.hpp, trajectory/trajectory_bounds.hpp,
# util/identifier.hpp) is constants and inline functions: it links no other layer, so jointctl is
# the client alone (no simulator, no yaml-cpp).
target_include_directories(jointd_protocol PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(jointd_protocol PUBLIC nlohmann_json::nlohmann_json PRIVATE jointd_warnings)

add_library(jointd_service
  command_handler.cpp
  control_server.cpp
)
target_link_libraries(jointd_service PUBLIC jointd_protocol jointd_config PRIVATE spdlog::spdlog jointd_warnings)

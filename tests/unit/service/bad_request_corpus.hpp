#pragma once
// Request lines the protocol must refuse, with the error code and a piece of the message that
// names what is wrong and what is allowed. Run through the parser (protocol_test) and through a
// real socket (control_server_test).

#include <string>
#include <vector>

#include "service/protocol.hpp"

namespace jointd::test {

struct BadRequest {
  std::string line;
  service::ErrorCode code;
  std::string message_part;
  bool id_echoed;  ///< the reply carries the line's id (else "id": null)
};

inline std::vector<BadRequest> bad_request_corpus() {
  using service::ErrorCode;
  return {
      {"", ErrorCode::bad_json, "not valid JSON", false},
      {"status", ErrorCode::bad_json, "not valid JSON", false},
      {R"({"id": 1, "cmd": "status")", ErrorCode::bad_json, "not valid JSON", false},
      {"[1, 2]", ErrorCode::bad_json, "a JSON array; allowed: one JSON object", false},
      {"\"status\"", ErrorCode::bad_json, "a JSON string", false},
      {"{\"id\": 1, \"cmd\": \"st\xff\"}", ErrorCode::bad_json, "not valid JSON", false},  // not UTF-8
      {R"({"cmd": "status"})", ErrorCode::bad_field, "missing field 'id'", false},
      {R"({"id": -1, "cmd": "status"})", ErrorCode::bad_field, "'id' is -1; allowed: an integer 0 to", false},
      {R"({"id": 1.5, "cmd": "status"})", ErrorCode::bad_field, "'id' is 1.5", false},
      {R"({"id": "7", "cmd": "status"})", ErrorCode::bad_field, "'id' is \"7\"", false},
      {R"({"id": 9007199254740992, "cmd": "status"})", ErrorCode::bad_field,
       "allowed: an integer 0 to 9007199254740991", false},
      {"{\"id\": 2}", ErrorCode::bad_field, "missing field 'cmd': one of status, move, stop, estop, fault-reset, stats",
       true},
      {R"({"id": 3, "cmd": 5})", ErrorCode::bad_field, "'cmd' is a number", true},
      {R"({"id": 4, "cmd": "dance"})", ErrorCode::unknown_command,
       "unknown command \"dance\"; allowed: one of status, move", true},
      {R"({"id": 5, "cmd": "STATUS"})", ErrorCode::unknown_command, "unknown command \"STATUS\"", true},
      {R"({"id": 6, "cmd": "status", "verbose": true})", ErrorCode::bad_field,
       "unknown field 'verbose' for 'status'; allowed: id, cmd", true},
      {R"({"id": 7, "cmd": "move"})", ErrorCode::bad_field, "exactly one of 'trajectory'", true},
      {R"({"id": 8, "cmd": "move", "trajectory": "wave", "joints": []})", ErrorCode::bad_field, "exactly one of", true},
      {R"({"id": 9, "cmd": "move", "trajectory": ""})", ErrorCode::bad_field,
       "'trajectory' is \"\"; allowed: a name of 1 to 64", true},
      {R"({"id": 10, "cmd": "move", "trajectory": "../etc"})", ErrorCode::bad_field, "a-z A-Z 0-9 _ -", true},
      {R"({"id": 11, "cmd": "move", "joints": []})", ErrorCode::bad_field, "'joints' is []; allowed: a list of 1 to 8",
       true},
      {R"({"id": 12, "cmd": "move", "joints": {"joint": 0}})", ErrorCode::bad_field, "allowed: a list of 1 to 8", true},
      {R"({"id": 13, "cmd": "move", "joints": [5]})", ErrorCode::bad_field,
       "'joints[0]' is a number; allowed: an object", true},
      {R"({"id": 14, "cmd": "move", "joints": [{"target_rad": 1, "duration_s": 1}]})", ErrorCode::bad_field,
       "missing field 'joints[0].joint': an integer joint index 0 to 7", true},
      {R"({"id": 15, "cmd": "move", "joints": [{"joint": 8, "target_rad": 1, "duration_s": 1}]})", ErrorCode::bad_field,
       "'joints[0].joint' is 8; allowed: an integer joint index 0 to 7", true},
      {R"({"id": 16, "cmd": "move", "joints": [{"joint": 0, "duration_s": 1}]})", ErrorCode::bad_field,
       "missing field 'joints[0].target_rad': a number in [-100.0, 100.0] rad", true},
      {R"({"id": 17, "cmd": "move", "joints": [{"joint": 0, "target_rad": "1", "duration_s": 1}]})",
       ErrorCode::bad_field, "'joints[0].target_rad' is a string; allowed: a number", true},
      {R"({"id": 18, "cmd": "move", "joints": [{"joint": 0, "target_rad": 250, "duration_s": 1}]})",
       ErrorCode::bad_field, "'joints[0].target_rad' is 250; allowed: a number in [-100.0, 100.0] rad", true},
      // A number beyond a double's range is a JSON syntax error for the parser.
      {R"({"id": 19, "cmd": "move", "joints": [{"joint": 0, "target_rad": 1e400, "duration_s": 1}]})",
       ErrorCode::bad_json, "not valid JSON", false},
      {R"({"id": 20, "cmd": "move", "joints": [{"joint": 0, "target_rad": 1, "duration_s": 0}]})", ErrorCode::bad_field,
       "'joints[0].duration_s' is 0; allowed: a number in (0.0, 1000000.0] s", true},
      {R"({"id": 21, "cmd": "move", "joints": [{"joint": 0, "target_rad": 1, "duration_s": -1}]})",
       ErrorCode::bad_field, "'joints[0].duration_s' is -1", true},
      {R"({"id": 22, "cmd": "move", "joints": [{"joint": 0, "target_rad": 1, "duration_s": 1, "speed": 2}]})",
       ErrorCode::bad_field,
       "unknown field 'joints[0].speed' for a joint of a move; allowed: joint, target_rad, duration_s", true},
      {"{\"id\": 23, \"cmd\": \"move\", \"joints\": [{\"joint\": 1, \"target_rad\": 1, \"duration_s\": 1},"
       " {\"joint\": 1, \"target_rad\": 0, \"duration_s\": 1}]}",
       ErrorCode::bad_field, "'joints[1].joint' is 1 again; allowed: each joint once per move", true},
      {std::string(service::kMaxRequestBytes + 1, ' '), ErrorCode::line_too_long, "allowed: at most 262144 bytes",
       false},
      {R"({"id": 24, "cmd": "status", "x": )" + std::string(17, '[') + std::string(17, ']') + "}", ErrorCode::bad_json,
       "nested deeper than 16 levels", false},
      {R"({"id": 25, "cmd": "trajectory"})", ErrorCode::bad_field,
       "missing field 'waypoints': a list of 2 to 10000 objects {t_s, positions_rad, velocities_rad_s (optional)}",
       true},
      {R"({"id": 26, "cmd": "trajectory", "waypoints": [{"t_s": 0, "positions_rad": [0]}]})", ErrorCode::bad_field,
       R"('waypoints' is [{"positions_rad":[0],"t_s":0}]; allowed: a list of 2 to)", true},
      {"{\"id\": 27, \"cmd\": \"trajectory\", \"waypoints\": [{\"t_s\": 0, \"positions_rad\": [0]},"
       " {\"t_s\": 1, \"positions_rad\": [\"1\"]}]}",
       ErrorCode::bad_field, "'waypoints[1].positions_rad[0]' is a string; allowed: a number", true},
      {"{\"id\": 28, \"cmd\": \"trajectory\", \"waypoints\": [{\"t_s\": 0, \"positions_rad\": [0]},"
       " {\"t_s\": -1, \"positions_rad\": [1]}]}",
       ErrorCode::bad_field, "'waypoints[1].t_s' is -1; allowed: a number in [0.0, 1000000.0] s", true},
      {R"({"id": 29, "cmd": "trajectory", "joint_names": ["a", "a"], "waypoints": []})", ErrorCode::bad_field,
       "'joint_names[1]' is \"a\" again", true},
      {"{\"id\": 30, \"cmd\": \"trajectory\", \"waypoints\": [{\"t_s\": 0, \"positions_rad\": [0], \"accel\": [0]},"
       " {\"t_s\": 1, \"positions_rad\": [1]}]}",
       ErrorCode::bad_field,
       "unknown field 'waypoints[0].accel' for a waypoint; allowed: t_s, positions_rad, velocities_rad_s", true},
  };
}

}  // namespace jointd::test

#include "service/protocol.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "service/bad_request_corpus.hpp"

namespace jointd::service {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

Command parsed_command(const std::string& line) {
  const ParsedRequest r = parse_request(line);
  if (const auto* e = std::get_if<ProtocolError>(&r.body)) ADD_FAILURE() << line << ": " << e->message;
  return std::get<Command>(r.body);
}

TEST(Protocol, EveryCommandParsesToItsType) {
  EXPECT_TRUE(std::holds_alternative<StatusCommand>(parsed_command(R"({"id": 1, "cmd": "status"})")));
  EXPECT_TRUE(std::holds_alternative<StopCommand>(parsed_command(R"({"cmd": "stop", "id": 2})")));
  EXPECT_TRUE(std::holds_alternative<EstopCommand>(parsed_command(R"({"id": 3, "cmd": "estop"})")));
  EXPECT_TRUE(std::holds_alternative<FaultResetCommand>(parsed_command(R"({"id": 4, "cmd": "fault-reset"})")));
  EXPECT_TRUE(std::holds_alternative<StatsCommand>(parsed_command(R"({"id": 5, "cmd": "stats"})")));
  EXPECT_EQ(command_names(),
            (std::vector<std::string>{"status", "move", "stop", "estop", "fault-reset", "stats", "trajectory"}));
}

TEST(Protocol, AMoveIsNamedOrInline) {
  const auto named = std::get<MoveCommand>(parsed_command(R"({"id": 1, "cmd": "move", "trajectory": "wave_2"})"));
  EXPECT_EQ(named.trajectory, "wave_2");
  EXPECT_TRUE(named.joints.empty());

  const auto inline_move = std::get<MoveCommand>(parsed_command(
      R"({"id": 2, "cmd": "move", "joints": [{"joint": 1, "target_rad": -0.5, "duration_s": 2}, {"joint": 0, "target_rad": 1, "duration_s": 0.25}]})"));
  EXPECT_TRUE(inline_move.trajectory.empty());
  ASSERT_EQ(inline_move.joints.size(), 2u);
  EXPECT_EQ(inline_move.joints[0].joint, 1u);
  EXPECT_DOUBLE_EQ(inline_move.joints[0].target_rad, -0.5);
  EXPECT_DOUBLE_EQ(inline_move.joints[0].duration_s, 2.0);
  EXPECT_EQ(inline_move.joints[1].joint, 0u);
  EXPECT_DOUBLE_EQ(inline_move.joints[1].duration_s, 0.25);
}

TEST(Protocol, ATrajectoryHasJointNamesAndWaypoints) {
  const auto t = std::get<TrajectoryCommand>(parsed_command(
      R"({"id": 3, "cmd": "trajectory", "joint_names": ["elbow", "shoulder"], "waypoints": [)"
      R"({"t_s": 0, "positions_rad": [0.1, 0.2]}, {"t_s": 1.5, "positions_rad": [0.3, -0.4], "velocities_rad_s": [0, 0]}]})"));
  EXPECT_EQ(t.joint_names, (std::vector<std::string>{"elbow", "shoulder"}));
  ASSERT_EQ(t.waypoints.size(), 2u);
  EXPECT_EQ(t.waypoints[1].t_s, 1.5);
  EXPECT_EQ(t.waypoints[1].positions_rad, (std::vector<double>{0.3, -0.4}));
  EXPECT_EQ(t.waypoints[1].velocities_rad_s, (std::vector<double>{0.0, 0.0}));
  EXPECT_TRUE(t.waypoints[0].velocities_rad_s.empty());
  // Without joint_names: every joint, in the config's order (the handler knows them).
  EXPECT_TRUE(std::get<TrajectoryCommand>(
                  parsed_command(R"({"id": 4, "cmd": "trajectory", "waypoints": [)"
                                 R"({"t_s": 0, "positions_rad": [0]}, {"t_s": 1, "positions_rad": [1]}]})"))
                  .joint_names.empty());
}

TEST(Protocol, ATrajectoryRequestLineIsThisJson) {
  const TrajectoryCommand t{{"shoulder"}, {{0.0, {0.5}, {}}, {2.0, {1.0}, {0.0}}}};
  EXPECT_EQ(request_line(7, t),
            R"({"cmd":"trajectory","id":7,"joint_names":["shoulder"],"waypoints":[{"positions_rad":[0.5],"t_s":0.0},)"
            R"({"positions_rad":[1.0],"t_s":2.0,"velocities_rad_s":[0.0]}]})"
            "\n");
}

TEST(Protocol, TheIdIsKeptForTheReply) {
  EXPECT_EQ(parse_request(R"({"id": 0, "cmd": "status"})").id, 0u);
  EXPECT_EQ(parse_request(R"({"id": 9007199254740991, "cmd": "status"})").id, kMaxRequestId);
  // A request refused for its content still has its id echoed.
  EXPECT_EQ(parse_request(R"({"id": 77, "cmd": "dance"})").id, 77u);
}

TEST(Protocol, EveryBadRequestGetsItsCodeAndAMessageNamingWhatIsAllowed) {
  for (const test::BadRequest& bad : test::bad_request_corpus()) {
    SCOPED_TRACE(bad.line.substr(0, 120));
    const ParsedRequest r = parse_request(bad.line);
    ASSERT_TRUE(std::holds_alternative<ProtocolError>(r.body));
    const auto& error = std::get<ProtocolError>(r.body);
    EXPECT_EQ(to_string(error.code), to_string(bad.code));
    EXPECT_THAT(error.message, HasSubstr(bad.message_part));
    EXPECT_EQ(r.id.has_value(), bad.id_echoed);
  }
}

TEST(Protocol, RepliesAreOneObjectPerLineEchoingTheId) {
  const std::string ok = ok_reply(7, {{"state", "holding"}, {"ok", false}, {"id", 99}});
  ASSERT_EQ(ok.back(), '\n');
  EXPECT_EQ(ok.find('\n'), ok.size() - 1);
  EXPECT_EQ(json::parse(ok), (json{{"id", 7}, {"ok", true}, {"state", "holding"}}));
  EXPECT_EQ(json::parse(ok_reply(8, nullptr)), (json{{"id", 8}, {"ok", true}}));

  const json error = json::parse(error_reply(std::nullopt, {ErrorCode::busy, "slow down\nplease"}));
  EXPECT_EQ(error, (json{{"id", nullptr}, {"ok", false}, {"error", "busy"}, {"message", "slow down\nplease"}}));
  // A message that is not UTF-8 is repaired, not thrown on.
  EXPECT_NO_THROW(error_reply(1, {ErrorCode::internal, "bad \xff byte"}));
}

TEST(Protocol, ErrorCodesHaveStableNames) {
  for (const char* name : {"bad_json", "bad_field", "unknown_command", "line_too_long", "busy", "rejected",
                           "not_permitted", "too_many_clients", "idle_timeout", "internal"}) {
    const auto code = error_code_from_string(name);
    ASSERT_TRUE(code.has_value()) << name;
    EXPECT_EQ(to_string(*code), name);
  }
  EXPECT_FALSE(error_code_from_string("ok").has_value());
}

TEST(Protocol, RequestLinesParseBackToTheSameCommand) {
  MoveCommand move;
  move.joints = {{0, 0.5, 1.0}, {3, -1.25, 0.5}};
  const std::string line = request_line(12, move);
  ASSERT_EQ(line.back(), '\n');
  const ParsedRequest r = parse_request(std::string_view(line).substr(0, line.size() - 1));
  EXPECT_EQ(r.id, 12u);
  const auto& back = std::get<MoveCommand>(std::get<Command>(r.body));
  ASSERT_EQ(back.joints.size(), 2u);
  EXPECT_EQ(back.joints[1].joint, 3u);
  EXPECT_DOUBLE_EQ(back.joints[1].target_rad, -1.25);
  EXPECT_EQ(json::parse(request_line(3, FaultResetCommand{})), (json{{"id", 3}, {"cmd", "fault-reset"}}));
}

}  // namespace
}  // namespace jointd::service

#include "service/control_server.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>

#include <fstream>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "service/bad_request_corpus.hpp"
#include "service/control_client.hpp"
#include "service/server_fixture.hpp"

namespace jointd::service {
namespace {

using nlohmann::json;
using test::ServerFixture;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr std::chrono::milliseconds kNoWait{0};

// The reply that is already waiting (the server was pumped): never waits for the server.
json reply_of(ControlClient& client) { return client.read_reply(std::chrono::milliseconds(1000)); }

bool closed_by_server(ControlClient& client) {
  try {
    client.read_reply(std::chrono::milliseconds(1000));
  } catch (const ClientError& e) {
    return std::string(e.what()).find("closed the connection") != std::string::npos;
  }
  return false;
}

TEST(ControlServer, EveryCommandReachesTheHandlerAndTheReplyEchoesTheId) {
  ServerFixture f;
  ControlClient client(f.path());
  f.pump();
  const std::vector<std::string> lines = {
      R"({"id": 10, "cmd": "status"})",      R"({"id": 11, "cmd": "move", "trajectory": "wave"})",
      R"({"id": 12, "cmd": "stop"})",        R"({"id": 13, "cmd": "estop"})",
      R"({"id": 14, "cmd": "fault-reset"})", R"({"id": 15, "cmd": "stats"})"};
  for (const std::string& line : lines) {
    client.send_raw(line + "\n");
    f.pump();
  }
  for (std::uint64_t id = 10; id <= 15; ++id) {
    const json r = reply_of(client);
    EXPECT_EQ(r["id"], id);
    EXPECT_EQ(r["ok"], true) << r.dump();
  }
  EXPECT_THAT(f.handler.calls, ElementsAre("status", "move", "stop", "estop", "fault-reset", "stats"));
  EXPECT_EQ(f.server().counters().requests_served, 6u);
}

TEST(ControlServer, HandlerErrorsAndExceptionsBecomeErrorReplies) {
  ServerFixture f;
  ControlClient client(f.path());
  f.pump();
  client.send_raw(R"({"id": 1, "cmd": "fault-reset"})"
                  "\n");
  f.pump();
  const json refused = reply_of(client);
  EXPECT_EQ(refused, (json{{"id", 1}, {"ok", false}, {"error", "not_permitted"}, {"message", "no active fault"}}));

  f.handler.throw_on_status = true;
  client.send_raw(R"({"id": 2, "cmd": "status"})"
                  "\n");
  f.pump();
  const json failed = reply_of(client);
  EXPECT_EQ(failed["id"], 2);
  EXPECT_EQ(failed["error"], "internal");
  EXPECT_THAT(failed["message"].get<std::string>(), HasSubstr("snapshot unavailable"));
}

TEST(ControlServer, TheBadRequestCorpusGetsErrorRepliesAndNeverReachesTheHandler) {
  ServiceSettings s = test::test_settings();
  s.request_burst = 1000;  // bad lines count against the rate too: not the subject here
  ServerFixture f(s);
  ControlClient client(f.path());
  f.pump();
  for (const test::BadRequest& bad : test::bad_request_corpus()) {
    if (bad.code == ErrorCode::line_too_long) continue;  // closes the connection: its own test
    SCOPED_TRACE(bad.line);
    client.send_raw(bad.line + "\n");
    f.pump();
    const json r = reply_of(client);
    EXPECT_EQ(r["ok"], false);
    EXPECT_EQ(r["error"], std::string(to_string(bad.code)));
    EXPECT_THAT(r["message"].get<std::string>(), HasSubstr(bad.message_part));
    EXPECT_EQ(!r["id"].is_null(), bad.id_echoed);
  }
  EXPECT_TRUE(f.handler.calls.empty());
  // The connection survived all of it.
  client.send_raw(R"({"id": 99, "cmd": "status"})"
                  "\r\n");
  f.pump();
  EXPECT_EQ(reply_of(client)["ok"], true);
}

TEST(ControlServer, AnOversizedLineIsRefusedAndTheConnectionClosed) {
  ServerFixture f;
  ControlClient unterminated(f.path());
  ControlClient terminated(f.path());
  f.pump();
  // In pieces the server reads as they come: a line this long does not fit in the socket's buffer.
  auto send_in_pieces = [&](ControlClient& c, const std::string& bytes) {
    for (std::size_t at = 0; at < bytes.size(); at += 8192) {
      c.send_raw(bytes.substr(at, 8192));
      f.pump();
    }
  };
  send_in_pieces(unterminated, std::string(kMaxRequestBytes + 100, 'x'));  // no newline ever comes
  send_in_pieces(terminated, R"({"id": 1, "cmd": "status", "pad": ")" + std::string(kMaxRequestBytes, 'p') + "\"}\n");
  f.pump();
  for (ControlClient* c : {&unterminated, &terminated}) {
    const json r = reply_of(*c);
    EXPECT_EQ(r["error"], "line_too_long");
    EXPECT_TRUE(r["id"].is_null());
    EXPECT_THAT(r["message"].get<std::string>(), HasSubstr("at most 262144 bytes"));
    EXPECT_TRUE(closed_by_server(*c));
  }
  EXPECT_EQ(f.server().client_count(), 0u);
  EXPECT_TRUE(f.handler.calls.empty());
}

TEST(ControlServer, AClientThatNeverSendsIsToldAndClosedAfterTheIdleTimeout) {
  ServiceSettings s = test::test_settings();
  s.idle_timeout_s = 30.0;
  ServerFixture f(s);
  ControlClient idle(f.path());
  ControlClient busy(f.path());
  f.pump();
  f.clock.advance(std::chrono::seconds(20));
  busy.send_raw(R"({"id": 1, "cmd": "status"})"
                "\n");  // a request restarts its idle time
  f.pump();
  EXPECT_EQ(reply_of(busy)["ok"], true);
  f.clock.advance(std::chrono::milliseconds(9999));
  f.pump();
  EXPECT_EQ(f.server().client_count(), 2u);
  f.clock.advance(std::chrono::milliseconds(1));
  f.pump();
  const json r = reply_of(idle);
  EXPECT_EQ(r["error"], "idle_timeout");
  EXPECT_THAT(r["message"].get<std::string>(), HasSubstr("no request for 30 s"));
  EXPECT_TRUE(closed_by_server(idle));
  EXPECT_EQ(f.server().client_count(), 1u);
  EXPECT_EQ(f.server().counters().clients_timed_out, 1u);
}

TEST(ControlServer, ClientsBeyondMaxClientsAreToldAndClosedWhileTheOthersAreServed) {
  ServiceSettings s = test::test_settings();
  s.max_clients = 2;
  ServerFixture f(s);
  ControlClient first(f.path()), second(f.path());
  f.pump();
  ControlClient third(f.path());
  f.pump();
  const json r = reply_of(third);
  EXPECT_EQ(r["error"], "too_many_clients");
  EXPECT_THAT(r["message"].get<std::string>(), HasSubstr("2 clients are connected"));
  EXPECT_TRUE(closed_by_server(third));
  for (ControlClient* c : {&first, &second}) {
    c->send_raw(R"({"id": 5, "cmd": "status"})"
                "\n");
    f.pump();
    EXPECT_EQ(reply_of(*c)["ok"], true);
  }
  EXPECT_EQ(f.server().counters().clients_refused, 1u);
  EXPECT_EQ(f.server().client_count(), 2u);
}

TEST(ControlServer, AFloodGetsBusyRepliesBeyondTheRateAndTheHandlerSeesOnlyTheRate) {
  ServiceSettings s = test::test_settings();
  s.request_burst = 5;
  s.max_requests_per_s = 2.0;
  ServerFixture f(s);
  ControlClient flood(f.path());
  ControlClient calm(f.path());
  f.pump();
  std::string lines;
  for (int id = 1; id <= 20; ++id)
    lines += R"({"id": )" + std::to_string(id) +
             R"(, "cmd": "status"})"
             "\n";
  flood.send_raw(lines);  // 20 requests in one write, the clock standing still
  f.pump();
  std::vector<std::string> outcomes;
  for (int id = 1; id <= 20; ++id) {
    const json r = reply_of(flood);
    EXPECT_EQ(r["id"], id);  // in order, each echoing its own id
    outcomes.push_back(r["ok"] == true ? "ok" : r["error"].get<std::string>());
  }
  EXPECT_EQ(std::count(outcomes.begin(), outcomes.begin() + 5, "ok"), 5);
  EXPECT_EQ(std::count(outcomes.begin() + 5, outcomes.end(), "busy"), 15);
  EXPECT_EQ(f.handler.calls.size(), 5u);
  // Another client has its own bucket.
  calm.send_raw(R"({"id": 1, "cmd": "status"})"
                "\n");
  f.pump();
  EXPECT_EQ(reply_of(calm)["ok"], true);
  // One second refills two requests.
  f.clock.advance(std::chrono::seconds(1));
  flood.send_raw(lines.substr(0, 3 * lines.find('\n') + 3));
  f.pump();
  EXPECT_EQ(reply_of(flood)["ok"], true);
  EXPECT_EQ(reply_of(flood)["ok"], true);
  EXPECT_EQ(reply_of(flood)["error"], "busy");
  EXPECT_EQ(f.server().counters().requests_refused, 16u);
}

TEST(ControlServer, AClientThatDoesNotReadItsRepliesIsDroppedWithoutBlockingTheServer) {
  ServiceSettings s = test::test_settings();
  s.request_burst = 1'000'000;
  s.max_requests_per_s = 1e4;
  s.max_output_bytes = 4096;
  ServerFixture f(s);
  ControlClient deaf(f.path());
  ControlClient other(f.path());
  f.pump();
  std::string burst;
  for (int i = 0; i < 100; ++i)
    burst += R"({"id": 1, "cmd": "status"})"
             "\n";
  // The kernel's socket buffer takes replies first; then the server's bounded buffer; then the drop.
  for (int round = 0; round < 1000 && f.server().counters().clients_dropped == 0; ++round) {
    try {
      deaf.send_raw(burst);
    } catch (const ClientError&) {
      break;  // dropped while we were still sending
    }
    f.pump(1);
  }
  f.pump();
  EXPECT_EQ(f.server().counters().clients_dropped, 1u);
  EXPECT_EQ(f.server().client_count(), 1u);
  other.send_raw(R"({"id": 2, "cmd": "status"})"
                 "\n");
  f.pump();
  EXPECT_EQ(reply_of(other)["id"], 2);
}

TEST(ControlServer, TwoClientsAtOnceEachGetTheirOwnReplies) {
  ServerFixture f;
  ControlClient a(f.path()), b(f.path());
  f.pump();
  a.send_raw(R"({"id": 1, "cmd": "move", "joints": [{"joint": 0, "target_rad": 0.5, "duration_s": 1}]})"
             "\n");
  b.send_raw(R"({"id": 1, "cmd": "move", "trajectory": "wave"})"
             "\n");
  a.send_raw(R"({"id": 2, "cmd": "sta)");  // half a line: the rest comes later
  f.pump();
  a.send_raw(R"(tus"})"
             "\n");
  b.send_raw(R"({"id": 2, "cmd": "stop"})"
             "\n");
  f.pump();
  const json a1 = reply_of(a), b1 = reply_of(b), a2 = reply_of(a), b2 = reply_of(b);
  EXPECT_EQ(a1["id"], 1);
  EXPECT_EQ(a1["ok"], true);
  EXPECT_EQ(b1["id"], 1);
  EXPECT_EQ(b1["error"], "busy");  // a's move is running, move_while_moving: refuse
  EXPECT_EQ(a2["id"], 2);
  EXPECT_EQ(a2["state"], "moving");
  EXPECT_EQ(b2["id"], 2);
  EXPECT_EQ(b2["state"], "stopping");
}

TEST(ControlServer, ARequestSentJustBeforeTheClientHangsUpIsStillAnswered) {
  ServerFixture f;
  UniqueFd fd(::socket(AF_UNIX, SOCK_STREAM, 0));
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strcpy(addr.sun_path, f.path().c_str());
  ASSERT_EQ(::connect(fd.get(), reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  f.pump();
  const std::string line = R"({"id": 4, "cmd": "stats"})"
                           "\n";
  ASSERT_EQ(::send(fd.get(), line.data(), line.size(), 0), static_cast<ssize_t>(line.size()));
  ASSERT_EQ(::shutdown(fd.get(), SHUT_WR), 0);  // the server reads the request, then EOF
  f.pump();
  char buffer[1024];
  const ssize_t n = ::recv(fd.get(), buffer, sizeof buffer, 0);
  ASSERT_GT(n, 0);
  EXPECT_EQ(json::parse(std::string(buffer, static_cast<std::size_t>(n)))["id"], 4);
  EXPECT_EQ(::recv(fd.get(), buffer, sizeof buffer, 0), 0);  // then the server closes
  EXPECT_EQ(f.server().client_count(), 0u);
}

TEST(ControlServer, TheSocketHasTheConfiguredModeAndGroup) {
  ServiceSettings s = test::test_settings();
  s.socket_mode = 0660;
  s.socket_group = "root";  // exists everywhere; gid 0
  {
    ServerFixture f(s);
    struct stat st {};
    ASSERT_EQ(::stat(f.path().c_str(), &st), 0);
    EXPECT_TRUE(S_ISSOCK(st.st_mode));
    EXPECT_EQ(st.st_mode & 07777, 0660u);
    EXPECT_EQ(st.st_gid, 0u);
  }
  EXPECT_FALSE(std::filesystem::exists(s.socket_path));  // removed on destruction
  s.socket_group = "no-such-group-jointd";               // a warning, not a failure
  s.socket_mode = 0600;
  ServerFixture f(s);
  struct stat st {};
  ASSERT_EQ(::stat(f.path().c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0600u);
}

TEST(ControlServer, AStaleSocketIsReplacedAndALiveOneRefused) {
  const ServiceSettings s = test::test_settings();
  {  // a socket left behind by a process that died: bound, never listened, closed
    UniqueFd dead(::socket(AF_UNIX, SOCK_STREAM, 0));
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strcpy(addr.sun_path, s.socket_path.c_str());
    ASSERT_EQ(::bind(dead.get(), reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  }
  ASSERT_TRUE(std::filesystem::exists(s.socket_path));
  test::FakeCommandHandler handler;
  ControlServer live(s, handler);
  try {
    ControlServer second(s, handler);
    ADD_FAILURE() << "a second server started on a live socket";
  } catch (const ServiceError& e) {
    EXPECT_THAT(e.what(), HasSubstr("another process answers on " + s.socket_path));
  }
  EXPECT_TRUE(std::filesystem::exists(s.socket_path));  // the live one's socket is left alone
  ControlClient client(s.socket_path);
  live.serve_once(kNoWait);
  client.send_raw(R"({"id": 1, "cmd": "status"})"
                  "\n");
  live.serve_once(kNoWait);
  EXPECT_EQ(reply_of(client)["ok"], true);
}

TEST(ControlServer, StartUpFailuresSayWhatIsWrong) {
  test::FakeCommandHandler handler;
  ServiceSettings s = test::test_settings();
  std::ofstream(s.socket_path) << "not a socket";
  EXPECT_THAT([&] { ControlServer server(s, handler); },
              ::testing::ThrowsMessage<ServiceError>(HasSubstr("is not a socket")));
  std::filesystem::remove(s.socket_path);
  s.socket_path = "/nonexistent-jointd-dir/control.sock";
  EXPECT_THAT([&] { ControlServer server(s, handler); },
              ::testing::ThrowsMessage<ServiceError>(HasSubstr("directory /nonexistent-jointd-dir does not exist")));
}

TEST(ControlServer, OutOfFileDescriptorsPausesAcceptingInsteadOfSpinning) {
  ServerFixture f;
  UniqueFd fd(::socket(AF_UNIX, SOCK_STREAM, 0));  // made before the limit: connect needs no new fd
  std::vector<UniqueFd> fillers;                   // fill every free fd below the client's: accept finds none
  for (;;) {
    UniqueFd d(::open("/dev/null", O_RDONLY));
    if (!d || d.get() >= fd.get()) break;
    fillers.push_back(std::move(d));
  }
  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_NOFILE, &saved), 0);
  rlimit tight = saved;
  tight.rlim_cur = static_cast<rlim_t>(fd.get()) + 1;  // no fd above the client's: accept gets EMFILE
  ASSERT_EQ(::setrlimit(RLIMIT_NOFILE, &tight), 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strcpy(addr.sun_path, f.path().c_str());
  const int connected = ::connect(fd.get(), reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  f.pump(1);
  ASSERT_EQ(::setrlimit(RLIMIT_NOFILE, &saved), 0);
  ASSERT_EQ(connected, 0);
  EXPECT_EQ(f.server().client_count(), 0u);
  f.pump();  // paused: the queued connection waits
  EXPECT_EQ(f.server().client_count(), 0u);
  f.clock.advance(std::chrono::seconds(1));
  f.pump();
  EXPECT_EQ(f.server().client_count(), 1u);
}

TEST(ControlServer, RunServesOnItsOwnThreadUntilStopped) {
  const ServiceSettings s = test::test_settings();
  test::FakeCommandHandler handler;
  ControlServer server(s, handler);
  std::jthread thread([&](std::stop_token stop) { server.run(stop); });
  ControlClient client(s.socket_path);
  const json r = client.request(MoveCommand{"wave", {}});
  EXPECT_EQ(r["id"], 1);
  EXPECT_EQ(r["move_id"], 1);
  EXPECT_EQ(client.request(StatusCommand{})["id"], 2);
  thread.request_stop();
  thread.join();  // returns: the stop woke the poll
  EXPECT_EQ(handler.calls.size(), 2u);
}

}  // namespace
}  // namespace jointd::service

#pragma once
// A control server on a socket of its own in the temporary directory, with a manual clock:
// the test moves time and pumps the server on its own thread, so nothing depends on timing.
// Unix stream sockets deliver a write to the peer's queue before write() returns, so one
// serve_once(0) after a client's write sees it.

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <memory>
#include <string>

#include "service/control_server.hpp"
#include "service/fake_command_handler.hpp"

namespace jointd::test {

inline std::string unique_socket_path() {
  static std::atomic<int> n{0};
  return (std::filesystem::temp_directory_path() /
          ("jointd-" + std::to_string(::getpid()) + "-" + std::to_string(n++) + ".sock"))
      .string();
}

struct ManualClock {
  std::chrono::steady_clock::time_point now{std::chrono::seconds(1000)};
  void advance(std::chrono::duration<double> d) {
    now += std::chrono::duration_cast<std::chrono::steady_clock::duration>(d);
  }
};

inline ServiceSettings test_settings() {
  ServiceSettings s;
  s.socket_path = unique_socket_path();
  s.socket_group = "root";
  return s;
}

class ServerFixture {
 public:
  explicit ServerFixture(ServiceSettings settings = test_settings())
      : settings_(std::move(settings)),
        server_(std::make_unique<service::ControlServer>(settings_, handler, [this] { return clock.now; })) {}

  /// A few rounds: enough to accept, read, answer and write (each step is one round at most).
  void pump(int rounds = 3) {
    for (int i = 0; i < rounds; ++i) server_->serve_once(std::chrono::milliseconds(0));
  }
  service::ControlServer& server() { return *server_; }
  const std::string& path() const { return settings_.socket_path; }

  ManualClock clock;
  FakeCommandHandler handler;

 private:
  ServiceSettings settings_;
  std::unique_ptr<service::ControlServer> server_;
};

}  // namespace jointd::test

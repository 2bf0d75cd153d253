#pragma once
// A client of the control socket (jointctl, tests): connects, sends requests with increasing
// ids and returns the reply whose id matches. Blocking, with a timeout per reply; one thread.

#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "service/protocol.hpp"
#include "service/unique_fd.hpp"

namespace jointd::service {

/// Connecting or talking failed; the message is for the user ("jointd is not running: ...").
class ClientError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What a failed connect(2) on `path` means for the user: ENOENT/ECONNREFUSED "jointd is not
/// running", EACCES/EPERM "permission denied ... add your user to group jointd".
std::string connect_error_message(int err, const std::string& path);

class ControlClient {
 public:
  /// Connects to the socket; throws ClientError.
  explicit ControlClient(const std::string& socket_path);

  /// Sends the command with the next id (1, 2, ...) and waits up to `timeout` for its reply,
  /// skipping replies to other ids. A reply with "id": null (the server closes the
  /// connection: too many clients, idle timeout, line too long) is returned too. Throws
  /// ClientError when the connection ends, the reply is not JSON, or the timeout passes.
  nlohmann::json request(const Command& command, std::chrono::milliseconds timeout = std::chrono::seconds(5));

  /// Sends a raw line as it is (tests of the server's handling of bad input).
  void send_raw(const std::string& bytes);
  /// The next reply line, parsed; throws ClientError as request() does.
  nlohmann::json read_reply(std::chrono::milliseconds timeout);

  std::uint64_t last_id() const noexcept { return next_id_ - 1; }

 private:
  std::string path_;
  UniqueFd fd_;
  std::string in_;
  std::uint64_t next_id_ = 1;
};

}  // namespace jointd::service

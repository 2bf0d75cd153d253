#pragma once
// The control socket: a unix stream socket serving the protocol of service/protocol.hpp to at
// most max_clients clients, on one non-real-time thread that waits in poll().
//
// What a client cannot do to it: block it (sockets are non-blocking, replies are queued in a
// bounded buffer and a client leaving more than max_output_bytes unread is dropped), hold a
// slot forever (idle_timeout_s without a complete request closes it), make it parse without
// bound (a line over kMaxRequestBytes is refused with line_too_long and closes the connection;
// each wake-up reads at most one buffer per client, so a flood cannot starve the others), or
// make it call the handler faster than max_requests_per_s (a token bucket per client, burst
// request_burst; the rest get `busy`). None of this reaches the loop: the handler is the only
// way in (service/command_handler.hpp).
//
// Start-up: the constructor binds and listens, or throws ServiceError: another jointd answers on
// the path (refuse to start), the path is not a socket, or its directory is missing. A socket
// nobody answers on is stale and removed. The socket gets socket_mode and socket_group (a
// missing group, or one the process may not use, keeps the process's group, with a warning).
// Between bind and chmod the socket has the process umask's permissions (the unit's UMask=0027:
// no one outside the owner may connect).
//
// Threads: run() or serve_once() on one thread at a time (the server's); construct and destroy it
// while nothing runs it; wake() and counters() from any thread.
//
// Wiring (the daemon in service mode): construct the server before the drives are touched —
// its bind is what refuses a second jointd on the same socket — then run() it on a jthread of
// its own; request_stop() and join before the handler's state goes away.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <stop_token>
#include <string>
#include <vector>

#include <sys/types.h>

#include "config/service_config.hpp"
#include "service/command_handler.hpp"
#include "service/unique_fd.hpp"

namespace jointd::service {

/// Start-up failures of the control socket; the message is for the user.
class ServiceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Totals since construction.
struct ServerCounters {
  std::uint64_t requests_served = 0;   ///< passed to the handler (whatever it answered)
  std::uint64_t requests_refused = 0;  ///< answered `busy` by the rate limit
  std::uint64_t bad_requests = 0;      ///< answered with a parse error (bad_json, bad_field, ...)
  std::uint64_t clients_accepted = 0;
  std::uint64_t clients_refused = 0;    ///< too_many_clients
  std::uint64_t clients_timed_out = 0;  ///< idle_timeout
  std::uint64_t clients_dropped = 0;    ///< did not read their replies, or the socket failed
};

class ControlServer {
 public:
  using Clock = std::function<std::chrono::steady_clock::time_point()>;

  /// Binds and listens on settings.socket_path. `clock` drives the idle timeout and the rate
  /// limit (tests pass a manual one). Throws ServiceError.
  ControlServer(
      const ServiceSettings& settings, CommandHandler& handler,
      Clock clock = [] { return std::chrono::steady_clock::now(); });
  /// Closes every client and removes the socket file if it is still the one this server bound.
  ~ControlServer();
  ControlServer(const ControlServer&) = delete;
  ControlServer& operator=(const ControlServer&) = delete;

  /// Serves until `stop` is requested (the server thread's body). Does not throw.
  void run(std::stop_token stop);
  /// One round: waits up to max_wait (less when an idle deadline is nearer) for activity, then
  /// accepts, reads, answers, writes and expires what is due.
  void serve_once(std::chrono::milliseconds max_wait);
  /// Makes a waiting serve_once return early. Any thread, async-signal-safe.
  void wake() noexcept;

  std::size_t client_count() const noexcept { return clients_.size(); }
  ServerCounters counters() const noexcept;
  const std::string& socket_path() const noexcept { return settings_.socket_path; }

 private:
  struct Client {
    UniqueFd fd;
    std::string in;   // bytes after the last complete line
    std::string out;  // reply bytes not yet written
    std::chrono::steady_clock::time_point last_request;
    std::chrono::steady_clock::time_point refilled;
    double tokens = 0.0;
    bool closing = false;  // no more reading; closed once `out` is written
    bool dropped = false;  // closed at the end of this round, whatever is unwritten
    std::chrono::steady_clock::time_point closing_since;
  };

  void accept_clients();
  void read_from(Client& c);
  void handle_line(Client& c, std::string_view line);
  void queue_reply(Client& c, const std::string& line);  // drops the client past max_output_bytes
  void flush(Client& c);
  void close_after(Client& c, const std::string& last_line);
  void drop(Client& c, const std::string& why);
  bool take_token(Client& c);
  void expire(Client& c);
  std::chrono::milliseconds next_deadline_in(std::chrono::milliseconds cap) const;

  ServiceSettings settings_;
  CommandHandler& handler_;
  Clock clock_;
  UniqueFd listener_;
  UniqueFd wake_fd_;                                             // eventfd
  std::chrono::steady_clock::time_point accept_paused_until_{};  // after accept failed (EMFILE, ...)
  dev_t socket_dev_ = 0;
  ino_t socket_ino_ = 0;
  std::vector<Client> clients_;
  std::vector<char> read_buffer_;

  struct AtomicCounters {
    std::atomic<std::uint64_t> requests_served{0}, requests_refused{0}, bad_requests{0}, clients_accepted{0},
        clients_refused{0}, clients_timed_out{0}, clients_dropped{0};
  } counters_;
};

}  // namespace jointd::service

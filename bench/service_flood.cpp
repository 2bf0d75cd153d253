// bench_service_flood: what a flooding client costs the control server, and whether another
// client still gets answers while it floods. Not a Google Benchmark: it measures a server
// thread under load, with real sockets and the real clock, for a few seconds.
//
//   bench_service_flood [SECONDS]
//
// Phase 1 (rate limit off): one client pipelines status requests in batches of 100 and reads
// every reply: the server's raw throughput. Phase 2 (the default limit, 20/s, burst 20): the
// same flood; served vs refused (busy) per second, and a second client's round trips meanwhile.
// Phase 3: a client that writes and never reads: how long until it is dropped.

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <spdlog/spdlog.h>

#include "service/control_client.hpp"
#include "service/control_server.hpp"

namespace {

using namespace jointd;
using namespace jointd::service;
using Clock = std::chrono::steady_clock;

class InstantHandler : public CommandHandler {
 public:
  CommandResult status() override {
    return nlohmann::json{
        {"state", "holding"},
        {"fault", nullptr},
        {"move", nullptr},
        {"joints", {{{"name", "shoulder"}, {"position_rad", 0.5}, {"velocity_rad_s", 0.0}, {"torque_nm", 0.48}}}},
        {"loop", {{"cycles", 1}, {"overruns", 0}, {"missed_periods", 0}}}};
  }
  CommandResult move(const MoveCommand&) override { return nlohmann::json{{"move_id", 1}}; }
  CommandResult stop() override { return nlohmann::json::object(); }
  CommandResult estop() override { return nlohmann::json::object(); }
  CommandResult fault_reset() override { return nlohmann::json::object(); }
  CommandResult stats() override { return nlohmann::json::object(); }
  CommandResult trajectory(const TrajectoryCommand&) override { return nlohmann::json{{"move_id", 1}}; }
};

struct FloodResult {
  std::uint64_t ok = 0, busy = 0;
  double seconds = 0;
};

FloodResult flood(const std::string& path, double seconds) {
  ControlClient client(path);
  std::string batch;
  for (int i = 0; i < 100; ++i) batch += "{\"id\": 1, \"cmd\": \"status\"}\n";
  FloodResult r;
  const auto start = Clock::now();
  while (std::chrono::duration<double>(Clock::now() - start).count() < seconds) {
    client.send_raw(batch);
    for (int i = 0; i < 100; ++i) (client.read_reply(std::chrono::seconds(5))["ok"] == true ? r.ok : r.busy)++;
  }
  r.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return r;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::stod(argv[1]) : 3.0;
  spdlog::set_level(spdlog::level::warn);
  InstantHandler handler;
  ServiceSettings s;
  s.socket_path =
      (std::filesystem::temp_directory_path() / ("jointd-flood-" + std::to_string(::getpid()) + ".sock")).string();
  s.socket_group = "root";

  {  // Phase 1
    ServiceSettings open = s;
    open.max_requests_per_s = 1e9;
    open.request_burst = 1'000'000'000;
    ControlServer server(open, handler);
    std::jthread thread([&](std::stop_token st) { server.run(st); });
    const FloodResult r = flood(open.socket_path, seconds);
    std::printf("rate limit off:   %.0f requests/s served (%llu in %.1f s), %llu busy\n", double(r.ok) / r.seconds,
                static_cast<unsigned long long>(r.ok), r.seconds, static_cast<unsigned long long>(r.busy));
  }
  {  // Phase 2
    ControlServer server(s, handler);
    std::jthread thread([&](std::stop_token st) { server.run(st); });
    std::vector<double> rtt_ms;
    std::atomic<bool> done{false};
    std::jthread calm([&] {
      ControlClient client(s.socket_path);
      while (!done) {
        const auto t0 = Clock::now();
        client.request(StatusCommand{});
        rtt_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        std::this_thread::sleep_for(std::chrono::milliseconds(100));  // jointctl watch's rate
      }
    });
    const FloodResult r = flood(s.socket_path, seconds);
    done = true;
    calm.join();
    std::printf("limit 20/s, burst 20: %.1f requests/s served, %.0f/s refused busy (%llu ok, %llu busy in %.1f s)\n",
                double(r.ok) / r.seconds, double(r.busy) / r.seconds, static_cast<unsigned long long>(r.ok),
                static_cast<unsigned long long>(r.busy), r.seconds);
    std::printf("  meanwhile a second client at 10 Hz: %zu round trips, p50 %.3f ms, p99 %.3f ms, max %.3f ms\n",
                rtt_ms.size(), percentile(rtt_ms, 0.5), percentile(rtt_ms, 0.99), percentile(rtt_ms, 1.0));
  }
  {  // Phase 3
    ServiceSettings open = s;
    open.max_requests_per_s = 1e9;
    open.request_burst = 1'000'000'000;
    ControlServer server(open, handler);
    std::jthread thread([&](std::stop_token st) { server.run(st); });
    ControlClient deaf(open.socket_path);
    std::string batch;
    for (int i = 0; i < 100; ++i) batch += "{\"id\": 1, \"cmd\": \"status\"}\n";
    const auto t0 = Clock::now();
    std::uint64_t sent = 0;
    try {
      while (server.counters().clients_dropped == 0 && Clock::now() - t0 < std::chrono::seconds(10)) {
        deaf.send_raw(batch);
        sent += 100;
      }
    } catch (const ClientError&) {
    }
    while (server.counters().clients_dropped == 0 && Clock::now() - t0 < std::chrono::seconds(10))
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::printf("a client that never reads: dropped after %llu requests, %.1f ms (%s)\n",
                static_cast<unsigned long long>(sent),
                std::chrono::duration<double, std::milli>(Clock::now() - t0).count(),
                server.counters().clients_dropped ? "dropped" : "NOT dropped");
  }
  return 0;
}

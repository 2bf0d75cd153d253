// libFuzzer target: the control socket's request parser (service/protocol.hpp) on any bytes.
// Beyond "no crash, no sanitizer report", it checks the parser's promises:
//   - parse_request never throws, whatever the bytes (it is noexcept: a throw would terminate);
//   - an accepted request re-encoded by request_line parses back to the same command and id;
//   - every reply line it leads to is one line of valid JSON, echoing the id (or null).
// Seeds: tests/fuzz/corpus/service_request/ (one request line per file).

#include <cstddef>
#include <cstdint>
#include <string_view>

#include <nlohmann/json.hpp>

#include "service/protocol.hpp"

namespace {

using namespace jointd::service;

void check(bool ok) {
  if (!ok) __builtin_trap();
}

bool same(const Command& a, const Command& b) {
  if (a.index() != b.index()) return false;
  const auto* ma = std::get_if<MoveCommand>(&a);
  if (ma == nullptr) return true;
  const auto& mb = std::get<MoveCommand>(b);
  if (ma->trajectory != mb.trajectory || ma->joints.size() != mb.joints.size()) return false;
  for (std::size_t i = 0; i < ma->joints.size(); ++i)
    if (ma->joints[i].joint != mb.joints[i].joint || ma->joints[i].target_rad != mb.joints[i].target_rad ||
        ma->joints[i].duration_s != mb.joints[i].duration_s)
      return false;
  return true;
}

void check_reply_line(const std::string& line, RequestId id) {
  check(!line.empty() && line.back() == '\n' && line.find('\n') == line.size() - 1);
  const auto reply = nlohmann::json::parse(line, nullptr, false);
  check(reply.is_object());
  check(id ? reply["id"] == *id : reply["id"].is_null());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view line(reinterpret_cast<const char*>(data), size);
  const ParsedRequest request = parse_request(line);
  if (const auto* error = std::get_if<ProtocolError>(&request.body)) {
    check(!error->message.empty());
    check_reply_line(error_reply(request.id, *error), request.id);
    return 0;
  }
  check(request.id.has_value() && *request.id <= kMaxRequestId);
  const Command& command = std::get<Command>(request.body);
  std::string again = request_line(*request.id, command);
  check_reply_line(ok_reply(request.id, {{"echo", line}}), request.id);
  again.pop_back();  // the '\n'
  const ParsedRequest back = parse_request(again);
  check(back.id == request.id);
  check(std::holds_alternative<Command>(back.body) && same(std::get<Command>(back.body), command));
  return 0;
}

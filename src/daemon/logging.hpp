#pragma once
// spdlog set-up for the executables: under systemd (JOURNAL_STREAM set) messages go to the
// journal with their priority; otherwise to stderr. Only non-RT threads log.

namespace jointd {

void setup_logging();

}  // namespace jointd

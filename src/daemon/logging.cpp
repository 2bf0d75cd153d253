#include "daemon/logging.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/sinks/systemd_sink.h>
#include <spdlog/spdlog.h>

#include <cstdlib>

namespace jointd {

void setup_logging() {
  std::shared_ptr<spdlog::logger> logger;
  if (std::getenv("JOURNAL_STREAM") != nullptr) {
    logger = std::make_shared<spdlog::logger>("jointd", std::make_shared<spdlog::sinks::systemd_sink_mt>("jointd"));
    logger->set_pattern("%v");  // the journal adds time, unit and priority itself
  } else {
    logger = spdlog::stderr_color_mt("jointd");
    logger->set_pattern("%Y-%m-%d %H:%M:%S.%e %^%l%$ %v");
  }
  spdlog::set_default_logger(logger);
}

}  // namespace jointd

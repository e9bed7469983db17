#include "experiment/done.h"

#include <filesystem>
#include <system_error>

namespace scarp {

bool forget_stage_done(const std::string& dir) {
  std::error_code ec;
  return std::filesystem::remove(done_path(dir), ec);
}

}  // namespace scarp

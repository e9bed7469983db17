// Atomic file writes: the data goes to a temporary file beside the target, is flushed to disk
// (fsync), then renamed over the target, so a reader never sees a half-written file and a
// failed write (disk full, no permission) leaves the previous file untouched.
#pragma once

#include <string>
#include <string_view>

namespace scarp {

// Throws RunError naming the path and the system's reason on any failure.
void write_file_atomic(const std::string& path, std::string_view data);
std::string read_file(const std::string& path);  // throws InputError naming the path

}  // namespace scarp

#include "io/output_dir.h"

#include <filesystem>
#include <system_error>
#include <vector>

#include "engine/errors.h"
#include "io/atomic_file.h"

namespace scarp {

namespace fs = std::filesystem;

namespace {

std::string trim(std::string s) {
  const auto ws = [](char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t'; };
  while (!s.empty() && ws(s.back())) s.pop_back();
  std::size_t a = 0;
  while (a < s.size() && ws(s[a])) ++a;
  return s.substr(a);
}

std::string printable(const std::string& s) {
  std::string out;
  for (unsigned char c : s.substr(0, 40)) out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  return out;
}

}  // namespace

std::string read_output_fingerprint(const std::string& dir) {
  const fs::path p = fs::path(dir) / "fingerprint";
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return "";
  try {
    return trim(read_file(p.string()));
  } catch (const InputError&) {
    return "";
  }
}

OutputDirMode prepare_output_dir(const std::string& dir, const std::string& resolved_toml,
                                 const std::string& fingerprint, bool force) {
  if (dir.empty()) throw InputError("the output folder name is empty (set output.dir)");
  std::error_code ec;
  const fs::path d(dir);
  if (fs::exists(d, ec) && !fs::is_directory(d, ec))
    throw InputError(dir + " exists and is not a folder; choose another output.dir");
  fs::create_directories(d, ec);
  if (ec) throw RunError("cannot create the output folder " + dir + ": " + ec.message());

  OutputDirMode mode = OutputDirMode::fresh;
  const std::string have = read_output_fingerprint(dir);
  const bool empty = fs::is_empty(d, ec);
  if (ec) throw RunError("cannot read the output folder " + dir + ": " + ec.message());
  if (!have.empty() && have == fingerprint) {
    mode = OutputDirMode::resume;
  } else if (!have.empty() || !empty) {
    if (!force) {
      if (!have.empty())
        throw InputError(dir + " holds the results of another experiment (fingerprint " +
                         printable(have) + ", this experiment's is " + fingerprint + "; see " +
                         (d / "experiment.toml").string() +
                         "); choose another output.dir, or force to overwrite them");
      throw InputError(dir + " is not empty and holds no scarp results (no fingerprint file); "
                       "choose a new or empty output.dir, or force to write into it");
    }
    mode = OutputDirMode::replaced;
    // the other experiment's checkpoints must not be resumed by this one
    std::vector<fs::path> stale;
    for (auto it = fs::recursive_directory_iterator(d, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec))
      if (it->is_regular_file(ec) && it->path().extension() == ".ckpt") stale.push_back(it->path());
    for (const auto& p : stale) {
      fs::remove(p, ec);
      if (ec) throw RunError("cannot remove the old checkpoint " + p.string() + ": " + ec.message());
    }
  }
  // the configuration first: a folder with a fingerprint always has its experiment.toml
  write_file_atomic((d / "experiment.toml").string(), resolved_toml);
  write_file_atomic((d / "fingerprint").string(), fingerprint + "\n");
  return mode;
}

}  // namespace scarp

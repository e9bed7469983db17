#include "experiment/specimen.h"

#include <sstream>

#include "engine/errors.h"
#include "io/atomic_file.h"
#include "io/checkpoint.h"

namespace scarp {

namespace {
constexpr const char* kKind = "scarp-specimen";
}

void save_specimen(const std::string& path, const World& w, const SpecimenInfo& info) {
  std::ostringstream o;
  o.precision(17);
  o << "format = " << info.format << "\nstage = " << info.stage
    << "\nfingerprint = " << info.fingerprint << "\ng_level = " << info.g_level
    << "\nheight_m = " << info.height_m << "\nbox_left_m = " << info.box_left_m
    << "\nbox_right_m = " << info.box_right_m << "\nsurface_m = " << info.surface_m
    << "\nseed = " << info.seed << "\ndisks = " << w.size() << "\nend\n";
  w.save_state(o);
  write_file_atomic(path, encode_checkpoint(kKind, o.view()));
}

World load_specimen(const std::string& path, SpecimenInfo* info) {
  const std::string bytes = read_file(path);
  std::string payload;
  try {
    payload = decode_checkpoint(bytes, kKind, path);
  } catch (const CheckpointError& e) {
    throw InputError(std::string(e.what()) + " (is it a specimen written by scarp generate?)");
  }
  std::istringstream in(payload);
  SpecimenInfo s;
  std::string line;
  bool ended = false;
  while (std::getline(in, line)) {
    if (line == "end") {
      ended = true;
      break;
    }
    const auto eq = line.find(" = ");
    if (eq == std::string::npos) throw InputError(path + ": malformed specimen header");
    const std::string k = line.substr(0, eq), v = line.substr(eq + 3);
    try {
      if (k == "format") s.format = std::stoi(v);
      else if (k == "stage") s.stage = v;
      else if (k == "fingerprint") s.fingerprint = v;
      else if (k == "g_level") s.g_level = std::stod(v);
      else if (k == "height_m") s.height_m = std::stod(v);
      else if (k == "box_left_m") s.box_left_m = std::stod(v);
      else if (k == "box_right_m") s.box_right_m = std::stod(v);
      else if (k == "surface_m") s.surface_m = std::stod(v);
      else if (k == "seed") s.seed = std::stoul(v);
      else if (k == "disks") s.disks = std::stol(v);
    } catch (const std::exception&) {
      throw InputError(path + ": malformed specimen header value for '" + k + "'");
    }
  }
  if (!ended) throw InputError(path + ": malformed specimen header");
  if (s.format != 1)
    throw InputError(path + ": specimen format " + std::to_string(s.format) +
                     " is not supported (this scarp reads format 1)");
  World w;
  try {
    w.load_state(in);
  } catch (const std::exception& e) {
    throw InputError(path + ": " + e.what());
  }
  if (info) *info = s;
  return w;
}

}  // namespace scarp

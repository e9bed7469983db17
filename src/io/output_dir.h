// The output folder guard: a folder holds the results of one experiment only.
//
// A run writes <dir>/experiment.toml (the resolved configuration) and <dir>/fingerprint (the
// experiment's fingerprint, config/experiment_toml.h).  Starting a run in a folder whose
// fingerprint differs (another experiment's results) is refused unless forced; the same
// fingerprint means resume in place (checkpoints and finished outputs are reused).  The io
// layer does not depend on config: the caller passes the text and the fingerprint.
#pragma once

#include <string>

namespace scarp {

enum class OutputDirMode {
  fresh,     // new or empty folder
  resume,    // the same experiment's folder: continue in place
  replaced,  // another experiment's (or unknown) folder, taken over because forced
};

// Prepares `dir` for a run: creates it if needed, checks the fingerprint, then writes
// experiment.toml and fingerprint (atomically).  Refused (InputError, one line) when the folder
// holds another experiment's results (a different fingerprint) or is not empty and holds no
// fingerprint, unless `force`; forcing deletes that experiment's checkpoints (*.ckpt, so that no
// stage resumes from them) and keeps its other files.  RunError (one line, naming the path and
// the system's reason) when the folder cannot be created or written (no permission, disk full).
OutputDirMode prepare_output_dir(const std::string& dir, const std::string& resolved_toml,
                                 const std::string& fingerprint, bool force);

// The fingerprint recorded in `dir`, or "" if there is none.
std::string read_output_fingerprint(const std::string& dir);

}  // namespace scarp

// Checkpoints: a stage's serialised state in a self-checking container, written atomically,
// with the previous good one kept, so a run killed at any moment can resume.
//
// Container (all integers little-endian):
//   "SCARPCKP"            8 bytes, magic
//   format version        uint32 (kCheckpointVersion)
//   kind length, kind     uint32, then that many bytes: what the payload is ("fault", ...)
//   payload length        uint64
//   payload               the stage's bytes (World::save_state plus its own progress)
//   CRC-32                uint32, zlib crc32 of the payload
//
// Files: <dir>/<stem>.ckpt (newest) and <dir>/<stem>.prev.ckpt (the one before).  A save
// writes <stem>.next.ckpt atomically first, then rotates by rename, so one good checkpoint
// exists at every moment and a failed write (disk full, no permission) changes nothing.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "engine/errors.h"

namespace scarp {

inline constexpr std::uint32_t kCheckpointVersion = 1;
inline constexpr std::size_t kCheckpointMaxKind = 64;  // longest kind string

// Bytes that are not a valid checkpoint of the expected kind and version.  One line.
struct CheckpointError : InputError {
  using InputError::InputError;
};

// The container around a payload.  `version` is for tests (writing another version).
// Throws std::invalid_argument for an empty or over-long kind.
std::string encode_checkpoint(std::string_view kind, std::string_view payload,
                              std::uint32_t version = kCheckpointVersion);

// The payload of a checkpoint held in memory.  Throws CheckpointError, a one-line message
// starting with `name` (a path, for messages), when the bytes are truncated, corrupt (bad
// magic, bad CRC, trailing bytes), of another format version or of another kind.
std::string decode_checkpoint(std::string_view bytes, std::string_view kind,
                              const std::string& name = "checkpoint");

std::string checkpoint_path(const std::string& dir, const std::string& stem);           // .ckpt
std::string previous_checkpoint_path(const std::string& dir, const std::string& stem);  // .prev.ckpt

// Saves a payload as the newest checkpoint; the former newest (if valid) becomes the previous
// one.  Creates `dir` if needed.  Throws RunError (one line, naming the path and the system's
// reason) when it cannot write; the existing checkpoints are then untouched.
void save_checkpoint(const std::string& dir, const std::string& stem, std::string_view kind,
                     std::string_view payload);

// Receives one-line warnings (an invalid checkpoint skipped, the previous one used).
using WarningSink = std::function<void(const std::string&)>;

// The newest valid payload of this kind: <stem>.ckpt, else <stem>.prev.ckpt; nothing if
// neither is valid (or none exists).  Every file refused is reported to `warn` (default:
// stderr, "scarp: warning: ...") and never thrown.
std::optional<std::string> load_checkpoint(const std::string& dir, const std::string& stem,
                                           std::string_view kind, const WarningSink& warn = {});

}  // namespace scarp

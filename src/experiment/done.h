// "Is this stage finished for this experiment?", asked one way for every stage: a finished stage
// folder holds a done-manifest (layout::kDone; io/record.h) naming the stage, the fingerprint of
// the configuration that made it and the stage's result record.  It is written atomically and
// last, so its presence means every other file of the stage is written.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "engine/errors.h"
#include "experiment/layout.h"
#include "io/record.h"

namespace scarp {

inline std::string done_path(const std::string& dir) { return dir + "/" + layout::kDone; }

// The stage's manifest in `dir`: nullopt when there is none; RecordError when it is unreadable
// or of another stage or record version.
template <record::Described R>
std::optional<record::Done<R>> read_stage_done(const std::string& dir, std::string_view stage) {
  return record::read_done<R>(done_path(dir), stage);
}

// The result of the finished stage in `dir` when it was made by `fingerprint` (by any
// configuration when empty); nullopt otherwise: no manifest, a damaged one, one of an older
// scarp's record version or of another stage, or another configuration's.  `why`, when given,
// gets the reason in one line (empty when there is simply no manifest).
template <record::Described R>
std::optional<R> finished_result(const std::string& dir, std::string_view stage,
                                 std::string_view fingerprint, std::string* why = nullptr) {
  try {
    std::optional<record::Done<R>> d = read_stage_done<R>(dir, stage);
    if (!d) {
      if (why) why->clear();
      return std::nullopt;
    }
    if (!fingerprint.empty() && d->header.fingerprint != fingerprint) {
      if (why) *why = done_path(dir) + " was made by another configuration";
      return std::nullopt;
    }
    return std::move(d->result);
  } catch (const InputError& e) {
    if (why) *why = std::string(e.what()) + " (an older scarp's, or damaged)";
    return std::nullopt;
  }
}

template <record::Described R>
void write_stage_done(const std::string& dir, std::string_view stage,
                      const std::string& fingerprint, const R& result) {
  record::write_done(done_path(dir), {std::string(stage), fingerprint}, result);
}

// Removes a stage's manifest (before it is run again); true when there was one.
bool forget_stage_done(const std::string& dir);

}  // namespace scarp

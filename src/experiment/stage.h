// What every long stage shares: where it writes, how it reports, how it checkpoints, and the
// settle-to-equilibrium loop.
//
// Determinism: every decision inside a loop (ratio checks, stiffness refreshes, guards, the
// end of a stage) happens at absolute step counts of the world, never on wall-clock time;
// checkpoints are written only at those boundaries and only read the state.  So a run that is
// killed and resumed from its last checkpoint ends bit-identical to one that never stopped.
#pragma once

#include <functional>
#include <limits>
#include <optional>
#include <sstream>
#include <string>

#include "engine/guards.h"
#include "engine/profile.h"
#include "engine/stiffness.h"
#include "engine/world.h"
#include "io/record.h"

namespace scarp {

class World;
class Progress;
class RunLog;

struct StageContext {
  std::string dir;                 // this stage's output folder (created)
  int threads = 0;
  double checkpoint_every_s = 60;  // wall-clock seconds between checkpoints (0 = every check)
  Progress* progress = nullptr;    // may be null (quiet)
  RunLog* log = nullptr;           // may be null
  Profile* profile = nullptr;      // --profile: where the stage's time goes (null: off)
  bool print_profile = true;       // the table to stdout at the stage's end (and profile.txt)
  // Test hook: called after each checkpoint is written with the world's step count.
  std::function<void(long)> after_checkpoint;

  void event(const std::string& stage, const std::string& text) const;
};

// Writes checkpoints of one stage no more often than the context's interval.
class Checkpointer {
 public:
  Checkpointer(const StageContext& ctx, std::string stem, std::string kind);
  // Calls save() (which returns the payload) and writes it if the interval has passed or
  // `force` is set.
  void maybe(const std::function<std::string()>& save, long step, bool force = false);
  // The newest valid payload, if any (warnings go to the log and stderr).
  std::optional<std::string> load() const;
  void remove() const;  // the stage finished: its checkpoints are no longer needed

 private:
  const StageContext& ctx_;
  std::string stem_, kind_;
  double last_ = -1e300;
};

// A checkpoint's payload: the stage's progress record (io/record.h), then the World state.
template <record::Described P>
std::string checkpoint_payload(const P& progress, const World& w) {
  std::ostringstream o;
  o << record::to_text(progress);
  w.save_state(o);
  return std::move(o).str();  // (moved out: the payload is the size of the bed)
}

// The progress record and the World of a payload read back.  A payload this scarp cannot read
// (an older scarp's record, or a damaged one) is refused by name, with what to do: RunError.
void refuse_checkpoint(const std::string& path, const std::string& stage, const std::string& why);
template <record::Described P>
P resume_from(const std::string& payload, World& w, const std::string& path, const std::string& stage) {
  std::istringstream in(payload);
  P p;
  try {
    p = record::from_text<P>(in, "its progress record");
    w.load_state(in);
  } catch (const std::exception& e) {
    refuse_checkpoint(path, stage, e.what());
  }
  return p;
}

// The --profile table of one stage; a no-op when the context has no profile.  It clears the
// profile when the stage starts, and finish() prints the table with the stage's wall time and
// writes it to <stage dir>/profile.txt.
class StageProfiler {
 public:
  StageProfiler(const StageContext& ctx, std::string stage);
  Profile* get() const { return ctx_.profile; }
  void finish() const;

 private:
  const StageContext& ctx_;
  std::string stage_;
  double t0_;
};

// An extra equilibrium criterion for settle(): a measure of the world (e.g. the mean surface
// elevation) that must change by less than `tol` over one window of `window_steps` steps (a
// multiple of check_every; windows end at absolute step multiples).  `last` is state: the
// measure at the previous window end; a caller that checkpoints saves and restores it, so that
// a resumed run ends where the uninterrupted one does.
struct RestCriterion {
  long window_steps = 0;  // 0 = off
  double tol = 0;
  std::function<double(const World&)> measure;
  double last = std::numeric_limits<double>::quiet_NaN();  // NaN: no window ended yet
  double change = std::numeric_limits<double>::quiet_NaN();  // over the last window that ended
};

struct SettleOptions {
  std::string stage = "settle";     // for messages and progress
  double ratio_target = 0.01;       // equilibrium: unbalanced-force ratio below this
  long check_every = 200;           // steps between ratio checks (at absolute multiples)
  long max_steps = 2000000;         // RunError beyond this
  double min_coordination = 1.0;    // and at least this many contacts per ball on average
  const DepthStiffness* stiffness = nullptr;  // refresh Eq. 13 at each check when given
  RestCriterion* rest = nullptr;    // also wait for this measure to rest, when given
  // When given and still < 0: set to the absolute step of the first check at which the balls
  // rest on their contacts (mean coordination >= min_coordination), e.g. a deposit has landed.
  long* landed_step = nullptr;
  GuardLimits guards;
};

struct SettleResult {
  long steps = 0;       // taken in this call
  double ratio = 0;     // at the end
};

// Steps the world until ratio < target at a check.  `checkpoint` (may be empty) is called at
// every check boundary with the step count, before the ratio is judged.
SettleResult settle(World& w, const SettleOptions& o, const StageContext& ctx,
                    const std::function<void(long)>& checkpoint);

// Helpers for stage payloads: key = value text lines (doubles in round-trip precision).
std::string kv_line(const std::string& key, double v);
std::string kv_line(const std::string& key, long v);
std::string kv_line(const std::string& key, const std::string& v);

}  // namespace scarp

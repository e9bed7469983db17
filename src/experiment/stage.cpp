#include "experiment/stage.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "engine/errors.h"
#include "engine/world.h"
#include "io/atomic_file.h"
#include "io/checkpoint.h"
#include "io/progress.h"
#include "io/run_log.h"

namespace scarp {

void StageContext::event(const std::string& stage, const std::string& text) const {
  if (log) log->event(stage, text);
  if (progress) progress->note("[" + stage + "] " + text);
}

void refuse_checkpoint(const std::string& path, const std::string& stage, const std::string& why) {
  throw RunError(path + ": not a checkpoint this scarp's " + stage +
                 " stage can resume (an older scarp's, or damaged: " + why +
                 "); delete it to run the stage from the start");
}

Checkpointer::Checkpointer(const StageContext& ctx, std::string stem, std::string kind)
    : ctx_(ctx), stem_(std::move(stem)), kind_(std::move(kind)), last_(wall_seconds()) {}

void Checkpointer::maybe(const std::function<std::string()>& save, long step, bool force) {
  const double t = wall_seconds();
  if (!force && t - last_ < ctx_.checkpoint_every_s) return;
  const Profile::Scope timed(ctx_.profile, "checkpoints");
  save_checkpoint(ctx_.dir, stem_, kind_, save());
  last_ = t;
  if (ctx_.after_checkpoint) ctx_.after_checkpoint(step);
}

std::optional<std::string> Checkpointer::load() const {
  return load_checkpoint(ctx_.dir, stem_, kind_, [this](const std::string& m) {
    if (ctx_.log) ctx_.log->warning(stem_, m);
    std::fprintf(stderr, "scarp: warning: %s\n", m.c_str());
  });
}

void Checkpointer::remove() const {
  std::error_code ec;
  std::filesystem::remove(checkpoint_path(ctx_.dir, stem_), ec);
  std::filesystem::remove(previous_checkpoint_path(ctx_.dir, stem_), ec);
}

SettleResult settle(World& w, const SettleOptions& o, const StageContext& ctx,
                    const std::function<void(long)>& checkpoint) {
  if (o.check_every <= 0) throw std::invalid_argument("settle: check_every must be > 0");
  const long start = w.step_count();
  const long rebuilds0 = w.rebuild_count();
  const double t_start = ctx.profile ? wall_seconds() : 0.0;
  GuardHistory hist;
  for (;;) {
    const long s = w.step_count();
    const long next = (s / o.check_every + 1) * o.check_every;  // absolute multiples
    w.step(next - s);
    {
      const Profile::Scope timed(ctx.profile, "guards");
      check_world(w, o.guards, o.stage, &hist);
    }
    if (o.stiffness) {
      const Profile::Scope timed(ctx.profile, "stiffness refresh (Eq. 13)");
      apply_depth_stiffness(w, *o.stiffness);
    }
    const double tc = ctx.profile ? wall_seconds() : 0.0;
    const Diagnostics d = w.diagnostics();
    const double ratio = d.unbalanced_ratio;
    if (o.landed_step && *o.landed_step < 0 && d.coordination >= o.min_coordination) {
      *o.landed_step = w.step_count();
      if (ctx.profile) {  // where the deposit's steps, rebuilds and time go: up to landing, then after
        ctx.profile->count("steps to landing", w.step_count() - start);
        ctx.profile->count("list rebuilds to landing", w.rebuild_count() - rebuilds0);
        ctx.profile->count("ms to landing", std::lround(1e3 * (wall_seconds() - t_start)));
      }
    }
    if (ctx.progress) ctx.progress->ratio(w.step_count(), ratio, o.ratio_target);
    // A falling cloud with a few hard impacts can show a small ratio too: equilibrium also
    // needs a bed that rests on its contacts (mean coordination >= min_coordination).
    bool rest = true;
    if (o.rest && o.rest->window_steps > 0) {
      rest = false;
      if (w.step_count() % o.rest->window_steps == 0) {
        const double m = o.rest->measure(w);
        if (std::isfinite(o.rest->last)) {
          o.rest->change = std::fabs(m - o.rest->last);
          rest = o.rest->change < o.rest->tol;
        }
        o.rest->last = m;
      }
    }
    if (ctx.profile) ctx.profile->add("equilibrium checks", wall_seconds() - tc);
    if (ratio < o.ratio_target && d.coordination >= o.min_coordination && rest)
      return {w.step_count() - start, ratio};
    if (w.step_count() - start >= o.max_steps) {
      std::ostringstream m;
      m << o.stage << ": no equilibrium after " << (w.step_count() - start)
        << " steps (unbalanced ratio " << ratio << ", target " << o.ratio_target
        << "); raise settle_max_steps or check the stiffness and damping";
      throw RunError(m.str());
    }
    // not converged: this boundary is a safe point to resume from
    if (checkpoint) checkpoint(w.step_count());
  }
}

StageProfiler::StageProfiler(const StageContext& ctx, std::string stage)
    : ctx_(ctx), stage_(std::move(stage)), t0_(wall_seconds()) {
  if (ctx_.profile) ctx_.profile->clear();
}

void StageProfiler::finish() const {
  if (!ctx_.profile) return;
  const std::string table = ctx_.profile->table(stage_, wall_seconds() - t0_);
  write_file_atomic(ctx_.dir + "/profile.txt", table);
  if (!ctx_.print_profile) return;
  std::fputs(table.c_str(), stdout);  // (stdout: the progress line is on stderr)
  std::fflush(stdout);
}

std::string kv_line(const std::string& key, double v) {
  std::ostringstream o;
  o.precision(17);
  o << key << " = " << v << "\n";
  return o.str();
}
std::string kv_line(const std::string& key, long v) { return key + " = " + std::to_string(v) + "\n"; }
std::string kv_line(const std::string& key, const std::string& v) { return key + " = " + v + "\n"; }

}  // namespace scarp

// Where a run's wall-clock time goes, part by part (`scarp <stage> --profile`, or
// SCARP_PROFILE=1).
//
// A Profile is a list of named parts, each with its seconds and its count of calls (or events),
// in the order the parts were first reported.  The engine reports the parts of a step (pair
// forces, motion, time-step refresh, waiting at barriers, list rebuilds); the stages report
// theirs (stiffness refreshes, guards, captures, checkpoints) around the engine's calls, so
// nothing is counted twice.  Parts inside the parallel region are averaged over the threads:
// every thread's time adds up to the region's wall time, so the shares add up to the stage's.
//
// Timing never steers a result: the profile only reads the clock.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace scarp {

// Seconds on a steady clock (for intervals only).  The one clock of the program.
inline double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

class Profile {
 public:
  struct Part {
    std::string name;
    double seconds = 0;
    long calls = 0;
  };

  // Adds `seconds` and `calls` to the part (created at the end of the list if new).
  void add(std::string_view part, double seconds, long calls = 1);
  // Counts events that take no time of their own (e.g. steps, rebuilds under a part).
  void count(std::string_view what, long n);
  const std::vector<Part>& parts() const { return parts_; }
  const std::vector<Part>& counts() const { return counts_; }
  double seconds_of(std::string_view part) const;
  long count_of(std::string_view what) const;  // counts and parts' calls
  void clear() { parts_.clear(), counts_.clear(); }
  void merge(const Profile& other);

  // The table a user reads: each part's seconds, share of `wall_s`, calls, and the time per
  // call; then the rest of the wall time as "other (unprofiled)", and the counts.
  std::string table(const std::string& title, double wall_s) const;

  // Times a block: adds the seconds from construction to destruction to `part` (no-op on a
  // null profile, so callers need no branch).
  class Scope {
   public:
    Scope(Profile* p, std::string_view part) : p_(p), part_(part), t0_(p ? wall_seconds() : 0.0) {}
    ~Scope() {
      if (p_) p_->add(part_, wall_seconds() - t0_);
    }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    Profile* p_;
    std::string_view part_;
    double t0_;
  };

 private:
  static Part& find(std::vector<Part>& v, std::string_view name);
  std::vector<Part> parts_, counts_;
};

// True when the environment asks every stage for its profile (SCARP_PROFILE set, not "0").
bool profile_from_environment();

}  // namespace scarp

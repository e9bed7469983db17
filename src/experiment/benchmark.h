// The shared benchmark (../shared/bench/README.md): a settled bed of ~30k disks in a 1 m box,
// gravity switched to 80 g, a fixed number of steps at a fixed time step.  Only the stepping
// loop is timed.
//
// The second case, `fault`, tracks the stages: the same bed in the fault container (a 60 degree
// reverse fault under x = 0, the study's Eq. 13 stiffness and friction) faulted at 80 g by the
// fault stage itself (run_fault: its automatic time step and speed, stiffness refreshes,
// guards, surface captures and checkpoints) to a small throw.  Timed: the stage's wall time
// less its closing output files.  A regression in the stages' overheads shows here and not in
// the first case.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace scarp {

struct BenchOptions {
  std::string kind = "bed";  // "bed" (the shared case) or "fault" (the fault stage on it)
  std::string bed_csv;      // columns x_m,y_m,r_m
  double throw_m = 0.002;   // fault: the throw to reach
  long steps = 20000;
  double dt = 2.0e-6;       // s
  double g_level = 80.0;
  int threads = 1;
  double skin = 0.3e-3;     // Verlet skin, m (the LAMMPS deck uses 0.3 mm)
  double rolling_friction = 0.0;  // disk-disk rolling resistance mu_r (0: none, as LAMMPS's deck)
};

struct BenchResult {
  std::size_t particles = 0;
  long steps = 0;
  int threads = 0;
  double seconds = 0;               // wall time of the stepping loop
  double particle_steps_per_s = 0;
  double mean_contacts = 0;         // mean contacts per disk at the end
  double peak_rss_bytes_per_particle = 0;
  long rebuilds = 0;
  std::size_t candidate_pairs = 0, cross_pairs = 0;
  double unbalanced_ratio = 0;
  std::string kind = "bed";
  std::vector<std::size_t> lane_balls;  // the balls of each thread's lane at the end
  std::string profile;                  // fault: the stage's --profile table
  int threads_in_use = 0;               // the thread governor's choice at the end
  long thread_switches = 0, thread_probes = 0;
  long thread_probe_steps = 0;       // the probes' steps and seconds, summed (the bed case)
  double thread_probe_seconds = 0;
  // ThreadGovernor::overhead() (NaN on one thread, and in the fault case, which does not report it)
  double governor_overhead = std::numeric_limits<double>::quiet_NaN();
};

BenchResult run_benchmark(const BenchOptions& opt);
std::string to_json(const BenchResult& r);

}  // namespace scarp

// Specimen generation (MODEL.md section 6, the paper's Sec. 3.2): layered pluviation of
// disks into the box, settling under 1 g, trimming to the bed height, settling again, and
// tagging the marker layers.  Writes into the stage folder:
//   specimen.scarp   the bed (loaded by consolidate, calibrate and fault)
//   summary.json     headline numbers (docs/outputs.md)
//   particles.csv    x_mm, y_mm, r_mm, marker_layer
//   particles.vtp    for ParaView
//   bed.png/.svg     the bed coloured by marker layer
#pragma once

#include <optional>
#include <string>

#include "config/experiment.h"
#include "engine/stiffness.h"
#include "experiment/bed.h"  // depth_stiffness_from, for the stages that include this
#include "experiment/stage.h"

namespace scarp {

struct GenerateResult {
  long disks = 0;
  double solid_fraction = 0;
  double unit_weight_kN_m3 = 0;
  double height_m = 0;          // mean surface elevation over the central bed
  double coordination = 0;
  double seconds = 0;           // wall time of this run (a resumed run counts its own part)
  long steps = 0;
  // Where the steps go (absolute step counts, so a resumed run gives the same): the deposit
  // falls until it rests on its contacts (mean coordination >= 1 at a check), then settles to
  // the unbalanced-force ratio; the trimmed bed settles again.
  long steps_to_landing = -1;   // the deposit's fall
  long steps_deposit = 0;       // the fall and the settling of the deposit, to the trim
  long steps_trimmed = 0;       // the trimmed bed's settling (and the target-weight one)
  std::string specimen_path;
};

GenerateResult run_generate(const ExperimentConfig& c, const StageContext& ctx);

// The result of the finished generate stage in `dir` (its done-manifest) when made by
// `fingerprint` (stage_fingerprint(c, Stage::Generate); any when empty), else nullopt.
// `why` gets the reason a manifest there is not reused (experiment/done.h, finished_result).
std::optional<GenerateResult> finished_generate(const std::string& dir, const std::string& fingerprint,
                                                std::string* why = nullptr);

// Tags marker layers: disks whose centre lies within +-thickness/2 of k * spacing get tag k
// (k = 1, 2, ...); the top marker is lowered to stay inside the bed (surface - thickness/2).
// Other disks get tag 0.  Returns the number of layers.
int tag_marker_layers(World& w, double spacing_m, double thickness_m, double surface_m);

// The disk count of each radius for n disks and count fractions (largest remainder).
std::vector<long> counts_for(long n, const std::vector<double>& fractions);

}  // namespace scarp

// The whole study in one command (`scarp run`): generate the bed (or reuse a finished one),
// consolidate it through consolidation.g_levels (run_consolidate, a bed saved at each level),
// optionally calibrate (calibration.enabled), fault at each fault.g_levels, analyse, and
// write one self-contained HTML report (<output.dir>/report.html) with the figures, the tables
// and the paper's text-stated results (MODEL.md section 9) beside the simulated ones.
//
// Resume in place: a finished stage is skipped on rerun (generate: its specimen.scarp and
// summary.json exist; consolidate: its summary.json and consolidation.csv, no checkpoint;
// calibrate: its summary.json, no checkpoint; fault-<N>g: its fault.done); an interrupted one continues from its
// checkpoint.  The analysis and the report are cheap and always redone.
#pragma once

#include <string>
#include <vector>

#include "config/experiment.h"
#include "experiment/analyze.h"
#include "experiment/calibrate.h"
#include "experiment/consolidate.h"
#include "experiment/fault.h"
#include "experiment/generate.h"
#include "experiment/stage.h"

namespace scarp {

struct StudyResult {
  GenerateResult generate;
  bool generate_reused = false;
  ConsolidateResult consolidate;  // filled when it ran in this call
  bool consolidate_ran = false, consolidate_reused = false;
  CalibrateResult calibrate;      // filled when it ran in this call
  bool calibrate_ran = false;
  std::vector<FaultResult> faults;  // ascending fault.g_levels order as configured
  StudyAnalysis analysis;
  std::string report_path;
  double seconds = 0;
};

// `base.dir` is the output folder (output.dir); each stage gets base with dir = base.dir/<sub>.
StudyResult run_study(const ExperimentConfig& c, const StageContext& base);

// The headline facts of a finished generate stage, measured again from its specimen.
GenerateResult read_generate_result(const ExperimentConfig& c, const std::string& dir);
bool generate_finished(const std::string& dir);
// consolidate/summary.json and consolidation.csv written, no checkpoint left.
bool consolidate_finished(const std::string& dir);

// Writes <output.dir>/report.html from what is on disk and in the results.
std::string write_study_report(const ExperimentConfig& c, const StudyResult& r);

}  // namespace scarp

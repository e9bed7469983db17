// The whole study in one command (`scarp run`): generate the bed (or reuse a finished one),
// consolidate it through consolidation.g_levels (run_consolidate, a bed saved at each level),
// optionally calibrate (calibration.enabled), fault at each fault.g_levels, analyse, and
// write one self-contained HTML report (<output.dir>/report.html) with the figures, the tables
// and the paper's text-stated results (MODEL.md section 9) beside the simulated ones.
//
// The study is a list of stages (study.cpp, study_stages), run in order.  Resume in place: a
// stage whose folder holds its done-manifest, made by this experiment's stage fingerprint
// (experiment/done.h), is skipped on rerun and its result read back from the manifest; an
// interrupted one continues from its checkpoint.  The analysis and the report are cheap and
// always redone.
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
  ConsolidateResult consolidate;  // run in this call, or read back from its done-manifest
  bool consolidate_ran = false, consolidate_reused = false;
  CalibrateResult calibrate;      // (when enabled) run in this call or read back
  bool calibrate_ran = false;
  std::vector<FaultResult> faults;  // ascending fault.g_levels order as configured
  StudyAnalysis analysis;
  std::string report_path;
  double seconds = 0;
};

// `base.dir` is the output folder (output.dir); each stage gets base with dir = base.dir/<sub>.
StudyResult run_study(const ExperimentConfig& c, const StageContext& base);

// Writes <output.dir>/report.html from what is on disk and in the results.
std::string write_study_report(const ExperimentConfig& c, const StudyResult& r);

}  // namespace scarp

// Every name and path of a run folder, in one place.  A stage asks here where its files go;
// analysis asks here which runs a folder holds.  (ARCHITECTURE.md, "Files a run writes", draws
// the tree.)
//
//   <root>/                      fingerprint, experiment.toml, run.log, report.html
//   <root>/generate/             specimen.scarp (the 1 g bed), summary.json, bed figures
//   <root>/consolidate/          specimen_<N>g.scarp at each level, consolidation.csv, ...
//   <root>/calibrate/            the Kn0 / m sweep (when enabled)
//   <root>/fault-<N>g[-<tag>]/   initial.scarp, specimen.scarp, markers_<T>.csv,
//                                particles_<T>.vtp, profiles.csv, analysis/
//   <root>/analyze/              the study's comparison across g-levels
// Each stage folder holds stage.done once the stage has finished (experiment/done.h).
//
// <N> is the g-level as %.6g ("80", "2.5"), <T> the throw in mm to 3 decimals with trailing
// zeros dropped ("10mm", "2.5mm", "0mm").
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace scarp::layout {

// stage folders
inline constexpr const char* kGenerate = "generate";
inline constexpr const char* kConsolidate = "consolidate";
inline constexpr const char* kCalibrate = "calibrate";
inline constexpr const char* kAnalyze = "analyze";
// every stage folder: the done-manifest (experiment/done.h), written last when the stage finishes
inline constexpr const char* kDone = "stage.done";
// files inside a fault folder
inline constexpr const char* kInitialSpecimen = "initial.scarp";  // the bed at N g, before slip
inline constexpr const char* kFinalSpecimen = "specimen.scarp";   // after the last capture
inline constexpr const char* kProfiles = "profiles.csv";          // surface change by capture
inline constexpr const char* kReaction = "reaction.csv";          // force on the block
inline constexpr const char* kRunAnalysis = "analysis";           // analyze's folder in a run
// the specimen a stage leaves (generate; a finished fault run)
inline constexpr const char* kSpecimen = "specimen.scarp";

std::string g_label(double g_level);      // 80 -> "80", 2.5 -> "2.5"
std::string throw_label(double throw_m);  // 0.01 -> "10mm", 0.0025 -> "2.5mm"

std::string stage_dir(const std::string& root, const char* stage);  // root/stage
// fault-<N>g, or fault-<N>g-<tag> (a rerun at another speed, say)
std::string fault_dir_name(double g_level, const std::string& tag = "");
std::string fault_dir(const std::string& root, double g_level, const std::string& tag = "");

std::string generated_specimen(const std::string& root);  // root/generate/specimen.scarp
std::string consolidated_specimen_name(double g_level);   // specimen_<N>g.scarp
std::string consolidated_specimen(const std::string& root, double g_level);

std::string markers_name(double throw_m);    // markers_<T>.csv
std::string particles_stem(double throw_m);  // particles_<T> (.vtp, _walls.vtp)
std::string consolidated_particles_stem(double g_level);  // particles_<N>g

// A fault folder's name read back: its g-level and tag; nullopt when the name is not one the
// layout makes (fault_dir_name(g, tag) must give the name back exactly).
struct FaultDirName {
  double g_level = 0;
  std::string tag;
};
std::optional<FaultDirName> parse_fault_dir_name(const std::string& name);

// The fault folders directly under root whose names parse, ascending by g-level then tag
// (untagged first).  Whether each is finished is the fault stage's question.
struct FaultRunDir {
  double g_level = 0;
  std::string tag;
  std::string path;
};
std::vector<FaultRunDir> fault_run_dirs(const std::string& root);

}  // namespace scarp::layout

namespace scarp {
// the labels every stage and figure uses
using layout::fault_dir_name;
using layout::g_label;
using layout::throw_label;
}  // namespace scarp

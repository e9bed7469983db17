// The experiment file: TOML in, ExperimentConfig out, strictly.
//
// Tables [specimen] [contact] [consolidation] [calibration] [fault] [output] plus the top-level
// keys name and threads; each key is the name of the struct field it sets (experiment.h) and
// every key is optional (the default is the reference study's value).  Everything is validated
// before any work starts: an unknown key (with the nearest valid key suggested), a wrong type,
// a value out of range or inconsistent with another, or a TOML syntax error is an InputError
// whose message has one line per problem, each `file:line:column: what is wrong; what to do`.
// The keys, units and ranges are documented in docs/experiment-file.md.
#pragma once

#include <string>
#include <string_view>

#include "config/experiment.h"

namespace scarp {

// Reads and validates an experiment file; source_path of the result is `path`.  Also reads and
// validates the optional measured-data files it names (calibration.measured_csv,
// output.measured_profiles_csv: io/measured_data.h), so that a bad one is refused before any
// stage runs, its problem after the key's position: `exp.toml:31:16:
// 'calibration.measured_csv': settle.csv:4: column 'g_level': ...`.  Throws InputError.
ExperimentConfig load_experiment(const std::string& path);

// Parses and validates TOML text; `name` is the file name used in messages (and stored as
// source_path).  Touches no file.  Throws InputError.
ExperimentConfig parse_experiment(std::string_view toml, const std::string& name);

// Validates a configuration built in code (or edited after loading, e.g. by a command-line
// override) with the same rules; `name` prefixes the messages.  Touches no file (the
// measured-data files are checked by load_experiment).  Throws InputError.
void validate_experiment(const ExperimentConfig& config, const std::string& name = "<config>");

// The full resolved configuration as TOML: every key, in the documented order, numbers in
// round-trip precision, so parse_experiment(dump_experiment(c), ...) gives back c (except
// source_path, written as a comment).  Used in the run log and to compare experiments.
std::string dump_experiment(const ExperimentConfig& config);

// A hash (16 hex digits) of the physics-relevant settings: every table except [output] and
// [biaxial] ([biaxial] but its confining_kPa too when calibration.strength_rolling_friction_grid
// is set: the study's calibration then runs biaxial tests; the strength keys only then), and
// not name, threads or source_path (results do not depend on them: runs are bit-identical for
// any thread count).  Two configurations with the same fingerprint produce the same results.
std::string fingerprint(const ExperimentConfig& config);

// The same for the settings one stage of the study depends on, so that a finished stage is
// reused when only other stages' settings change: Generate: [specimen] and [contact];
// Consolidate: those, [consolidation] and [calibration] but calibration.enabled (its Eq. 2
// comparison uses calibration.B_kPa and m); Fault (each g-level's run): [specimen],
// [contact], [fault] and the [consolidation] keys that shape the bed (not measure_radius_m,
// profile_points, profile_columns, which only say what consolidation measures).  The
// calibration's strength keys (calibration.strength_*, target_dilation_deg) change no
// consolidation and are left out of Consolidate's; Calibrate: Consolidate's and, when the
// strength grid is not empty, the strength keys and [biaxial] but biaxial.confining_kPa (the
// strength tests' settings; the whole experiment's fingerprint takes them the same way).
enum class Stage { Generate, Consolidate, Fault, Biaxial, Calibrate };
std::string stage_fingerprint(const ExperimentConfig& config, Stage stage);
// calibration.strength_* and calibration.target_dilation_deg (key without its table)
bool is_strength_calibration_key(std::string_view key);

// Experiment keys set from outside an experiment file (a sweep file, config/sweep.h).  A dotted
// key is a key of docs/experiment-file.md with its table ("fault.dip_deg"; "name" at the top).
bool is_experiment_key(std::string_view dotted_key);
// The nearest valid key from the same key table as the file's unknown-key messages:
// "(did you mean 'fault.dip_deg'?)", or the list of valid keys.
std::string suggest_experiment_key(std::string_view dotted_key);
// Sets one key of `config` from the TOML text of a value ("45", "[1, 40, 80]", "\"normal\"")
// with the experiment file's type rules (ranges and consistency: validate_experiment).  An
// unknown key (with the nearest one suggested) or a value of the wrong type is an InputError
// of one line starting with `where` (e.g. "sweep.toml:7:19").
void set_experiment_key(ExperimentConfig& config, std::string_view dotted_key,
                        std::string_view value_toml, const std::string& where);

}  // namespace scarp

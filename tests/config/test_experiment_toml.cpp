// The experiment file: strict parsing, one-line messages with file:line:column, dump round trip,
// fingerprint.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "config/experiment_toml.h"
#include "engine/errors.h"
#include "io/measured_data.h"

using namespace scarp;

namespace {

// The InputError message of parsing `toml` (fails the test if it parses).
std::string error_of(const std::string& toml) {
  try {
    parse_experiment(toml, "exp.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError for:\n" << toml;
  return "";
}

bool one_line(const std::string& s) { return s.find('\n') == std::string::npos; }

}  // namespace

TEST(ExperimentToml, EmptyFileGivesTheDefaults) {
  const ExperimentConfig c = parse_experiment("", "empty.toml");
  const ExperimentConfig d;
  EXPECT_EQ(c.source_path, "empty.toml");
  const auto body = [](const std::string& t) { return t.substr(t.find("\nname = ")); };
  EXPECT_EQ(body(dump_experiment(c)), body(dump_experiment(d)));
  EXPECT_EQ(fingerprint(c), fingerprint(d));
  EXPECT_NO_THROW(validate_experiment(d));
}

TEST(ExperimentToml, ReadsEveryKindOfValue) {
  const ExperimentConfig c = parse_experiment(R"(
name = "dip45"
threads = 4
[specimen]
radii_m = [0.002, 0.001]
count_fractions = [0.5, 0.5]
layers = 60
seed = 7
[contact]
stress_dependent = false
kn0_N_m = 6000000        # an integer where a number is expected
[fault]
dip_deg = 45
sense = "normal"
g_levels = [1, 40.5]
[output]
dir = "out/dip45"
vtk = false
)",
                                              "a.toml");
  EXPECT_EQ(c.name, "dip45");
  EXPECT_EQ(c.threads, 4);
  EXPECT_EQ(c.specimen.radii_m, (std::vector<double>{0.002, 0.001}));
  EXPECT_EQ(c.specimen.layers, 60);
  EXPECT_EQ(c.specimen.seed, 7ul);
  EXPECT_FALSE(c.contact.stress_dependent);
  EXPECT_EQ(c.contact.kn0_N_m, 6e6);
  EXPECT_EQ(c.fault.dip_deg, 45.0);
  EXPECT_EQ(c.fault.sense, "normal");
  EXPECT_EQ(c.fault.g_levels, (std::vector<double>{1, 40.5}));
  EXPECT_EQ(c.output.dir, "out/dip45");
  EXPECT_FALSE(c.output.vtk);
  // untouched keys keep the paper's values
  EXPECT_EQ(c.contact.friction, 0.73);
  EXPECT_EQ(c.fault.throw_m, 0.050);
}

TEST(ExperimentToml, InlineAndDottedTablesWork) {
  const ExperimentConfig c =
      parse_experiment("fault = { dip_deg = 30 }\ncontact.friction = 0.5\n", "x.toml");
  EXPECT_EQ(c.fault.dip_deg, 30.0);
  EXPECT_EQ(c.contact.friction, 0.5);
}

TEST(ExperimentToml, UnknownKeySuggestsTheNearest) {
  const std::string e = error_of("[fault]\ndip_deg = 60\n\n\n\n\n\n\n\n\n\ndip_degs = 45\n");
  EXPECT_EQ(e, "exp.toml:12:1: unknown key 'fault.dip_degs' (did you mean 'dip_deg'?)");
}

TEST(ExperimentToml, UnknownKeyInTheWrongTable) {
  const std::string e = error_of("[specimen]\nfriction = 0.5\n");
  EXPECT_EQ(e,
            "exp.toml:2:1: unknown key 'specimen.friction' (did you mean 'contact.friction'? it "
            "belongs in [contact])");
}

TEST(ExperimentToml, UnknownTableSuggestsTheNearest) {
  const std::string e = error_of("[faults]\ndip_deg = 60\n");
  EXPECT_TRUE(one_line(e)) << e;
  EXPECT_NE(e.find("exp.toml:1:"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown table 'faults' (did you mean 'fault'?)"), std::string::npos) << e;
}

TEST(ExperimentToml, UnknownKeyFarFromAnyListsTheValidOnes) {
  const std::string e = error_of("[output]\nzzzzzzzz = 1\n");
  EXPECT_NE(e.find("unknown key 'output.zzzzzzzz' (valid keys in [output]: dir, vtk, figures"),
            std::string::npos)
      << e;
}

TEST(ExperimentToml, WrongTypeNamesTheKeyAndTheFix) {
  const std::string e = error_of("[fault]\ndip_deg = \"sixty\"\n");
  EXPECT_EQ(e,
            "exp.toml:2:11: 'fault.dip_deg' must be a number (degrees), not a string; write e.g. "
            "dip_deg = 60.0");
}

TEST(ExperimentToml, WrongTypeForOtherKinds) {
  EXPECT_NE(error_of("[specimen]\nlayers = 50.5\n")
                .find("'specimen.layers' must be an integer, not a floating-point number (50.5); "
                      "write e.g. layers = 50"),
            std::string::npos);
  EXPECT_NE(error_of("[output]\nvtk = 1\n")
                .find("exp.toml:2:7: 'output.vtk' must be true or false, not an integer"),
            std::string::npos);
  EXPECT_NE(error_of("[fault]\nsense = 1\n").find("'fault.sense' must be a string, not an integer"),
            std::string::npos);
  EXPECT_NE(error_of("[specimen]\nradii_m = 0.001\n")
                .find("'specimen.radii_m' must be an array of numbers (m), not a floating-point number"),
            std::string::npos);
  EXPECT_NE(error_of("[specimen]\nradii_m = [0.001, \"x\"]\n")
                .find("exp.toml:2:19: 'specimen.radii_m[1]' must be a number (m), not a string"),
            std::string::npos);
  EXPECT_NE(error_of("fault = 3\n").find("'fault' must be a table ([fault]), not an integer"),
            std::string::npos);
  EXPECT_NE(error_of("[specimen]\nseed = -1\n").find("'specimen.seed' = -1 is out of range"),
            std::string::npos);
  EXPECT_NE(error_of("[fault]\nthrow_m = nan\n").find("'fault.throw_m' must be a finite number"),
            std::string::npos);
}

TEST(ExperimentToml, OutOfRange) {
  const std::string e = error_of("[contact]\nlocal_damping = 1.5\n");
  EXPECT_EQ(e,
            "exp.toml:2:17: 'contact.local_damping' = 1.5 is out of range: must be >= 0 and < 1");
  EXPECT_NE(error_of("[specimen]\nradii_m = [0.001, -0.002]\n")
                .find("'specimen.radii_m[1]' = -0.002 is out of range: every value must be > 0 m"),
            std::string::npos);
  EXPECT_NE(error_of("[specimen]\nbox_left_m = 0.1\n")
                .find("'specimen.box_left_m' = 0.1 is out of range: must be < 0 m"),
            std::string::npos);
  EXPECT_NE(error_of("[specimen]\nbox_right_m = -0.1\n")
                .find("'specimen.box_right_m' = -0.1 is out of range: must be > 0 m"),
            std::string::npos);
  EXPECT_NE(error_of("[specimen]\nlayers = 0\n").find("'specimen.layers' = 0 is out of range: must be >= 1"),
            std::string::npos);
  EXPECT_NE(error_of("[fault]\nspeed_m_s = -1\n").find("'fault.speed_m_s' = -1 is out of range: must be >= 0 m/s"),
            std::string::npos);
  EXPECT_NE(error_of("[specimen]\ncount_fractions = [1.2, -0.2, 0]\n")
                .find("'specimen.count_fractions[0]' = 1.2 is out of range: every value must be >= 0 and <= 1"),
            std::string::npos);
}

TEST(ExperimentToml, FractionsMustSumToOne) {
  const std::string e = error_of("[specimen]\ncount_fractions = [0.7, 0.1, 0.1]\n");
  EXPECT_EQ(e,
            "exp.toml:2:19: 'specimen.count_fractions' sum to 0.9, not 1 (within 1e-9); adjust "
            "them so they add up to exactly 1");
}

TEST(ExperimentToml, FractionsMustMatchTheRadii) {
  const std::string e = error_of("[specimen]\ncount_fractions = [0.5, 0.5]\n");
  EXPECT_EQ(e,
            "exp.toml:2:19: 'specimen.count_fractions' has 2 values but 'specimen.radii_m' has 3; "
            "give one count fraction per radius");
}

TEST(ExperimentToml, BadDip) {
  EXPECT_EQ(error_of("[fault]\ndip_deg = 90\n"),
            "exp.toml:2:11: 'fault.dip_deg' = 90 is out of range: must be > 0 and < 90 degrees");
  EXPECT_EQ(error_of("[fault]\ndip_deg = 0\n"),
            "exp.toml:2:11: 'fault.dip_deg' = 0 is out of range: must be > 0 and < 90 degrees");
}

TEST(ExperimentToml, NegativeThrow) {
  EXPECT_EQ(error_of("[fault]\nthrow_m = -0.05\n"),
            "exp.toml:2:11: 'fault.throw_m' = -0.05 is out of range: must be > 0 m");
}

TEST(ExperimentToml, GLevelBelowOne) {
  EXPECT_EQ(error_of("[fault]\ng_levels = [1, 0.5, 80]\n"),
            "exp.toml:2:12: 'fault.g_levels[1]' = 0.5 is out of range: every value must be >= 1 g");
  EXPECT_NE(error_of("[consolidation]\ng_levels = [0, 10]\n")
                .find("'consolidation.g_levels[0]' = 0 is out of range: every value must be >= 1 g"),
            std::string::npos);
  EXPECT_NE(error_of("[consolidation]\ng_levels = [1, 20, 10]\n")
                .find("'consolidation.g_levels' must be strictly increasing"),
            std::string::npos);
  EXPECT_NE(error_of("[fault]\ng_levels = [1, 40, 40]\n").find("lists 40 twice"), std::string::npos);
  EXPECT_NE(error_of("[fault]\ng_levels = []\n").find("'fault.g_levels' must not be empty"),
            std::string::npos);
}

TEST(ExperimentToml, FaultDampingAndKappaScale) {
  EXPECT_EQ(error_of("[fault]\nlocal_damping = -0.5\n"),
            "exp.toml:2:17: 'fault.local_damping' = -0.5 must be -1 (the bed's "
            "contact.local_damping) or in [0, 1)");
  EXPECT_NE(error_of("[fault]\nlocal_damping = 1\n").find("'fault.local_damping' = 1 is out of range"),
            std::string::npos);
  EXPECT_EQ(error_of("[fault]\nkappa_as_at_g = 0.5\n"),
            "exp.toml:2:17: 'fault.kappa_as_at_g' = 0.5 g must be 0 (Eq. 13 as calibrated) or a "
            "g-level >= 1");
  EXPECT_NE(error_of("[fault]\nkappa_as_at_g = -1\n").find("must be >= 0 g"), std::string::npos);
  EXPECT_EQ(error_of("[fault]\nwall_friction = -0.5\n"),
            "exp.toml:2:17: 'fault.wall_friction' = -0.5 must be -1 (the bed's "
            "contact.wall_friction) or >= 0");
  EXPECT_NE(error_of("[fault]\nwall_friction = -2\n").find("'fault.wall_friction' = -2 is out of range"),
            std::string::npos);
  const ExperimentConfig c =
      parse_experiment("[fault]\nlocal_damping = 0\nkappa_as_at_g = 1\n", "exp.toml");
  EXPECT_EQ(c.fault.local_damping, 0.0);
  EXPECT_EQ(c.fault.kappa_as_at_g, 1.0);
}

TEST(ExperimentToml, BadSenseSuggests) {
  EXPECT_EQ(error_of("[fault]\nsense = \"revrse\"\n"),
            "exp.toml:2:9: 'fault.sense' = 'revrse' is not valid: must be \"reverse\" or "
            "\"normal\" (did you mean 'reverse'?)");
}

TEST(ExperimentToml, Consistency) {
  EXPECT_NE(error_of("[fault]\nthrow_m = 0.02\n")
                .find("'fault.snapshot_throws_m' has 0.03 m, beyond 'fault.throw_m' = 0.02 m"),
            std::string::npos);
  EXPECT_NE(error_of("[fault]\nscan_x_min_m = 1.0\n")
                .find("'fault.scan_x_min_m' = 1 m must be less than 'fault.scan_x_max_m' = 0.85 m"),
            std::string::npos);
  EXPECT_NE(error_of("[specimen]\nlayer_thickness_m = 0.002\n")
                .find("is thinner than the largest disk"),
            std::string::npos);
  EXPECT_NE(error_of("[specimen]\nlayers = 5\n").find("cannot reach 'specimen.height_m'"),
            std::string::npos);
  EXPECT_NE(error_of("[specimen]\ndisks_per_layer = 100000\n").find("more than any packing can"),
            std::string::npos);
}

TEST(ExperimentToml, SyntaxError) {
  const std::string e = error_of("[fault]\ndip_deg = = 60\n");
  EXPECT_TRUE(one_line(e)) << e;
  EXPECT_EQ(e.rfind("exp.toml:2:", 0), 0u) << e;
  EXPECT_NE(e.find("TOML syntax error: "), std::string::npos) << e;
  const std::string dup = error_of("[fault]\ndip_deg = 60\ndip_deg = 45\n");
  EXPECT_EQ(dup.rfind("exp.toml:3:", 0), 0u) << dup;
  EXPECT_NE(dup.find("TOML syntax error"), std::string::npos) << dup;
}

TEST(ExperimentToml, SeveralProblemsOneLineEach) {
  const std::string e = error_of("[fault]\ndip_deg = 100\nthrow_m = -1\n[contact]\nfricton = 0.7\n");
  std::vector<std::string> lines;
  std::size_t a = 0;
  for (std::size_t b; (b = e.find('\n', a)) != std::string::npos; a = b + 1)
    lines.push_back(e.substr(a, b - a));
  lines.push_back(e.substr(a));
  ASSERT_EQ(lines.size(), 3u) << e;
  EXPECT_EQ(lines[0], "exp.toml:2:11: 'fault.dip_deg' = 100 is out of range: must be > 0 and < 90 degrees");
  EXPECT_EQ(lines[1], "exp.toml:3:11: 'fault.throw_m' = -1 is out of range: must be > 0 m");
  EXPECT_EQ(lines[2], "exp.toml:5:1: unknown key 'contact.fricton' (did you mean 'friction'?)");
}

TEST(ExperimentToml, ControlCharactersStayOnOneLine) {
  const std::string e = error_of("[fault]\n\"a\\nb\" = 1\n");
  EXPECT_TRUE(one_line(e)) << e;
  EXPECT_NE(e.find("'fault.a\\x0ab'"), std::string::npos) << e;
}

TEST(ExperimentToml, DumpRoundTrips) {
  ExperimentConfig c;
  c.name = "with \"quotes\" and \\ and\nnewline";
  c.threads = 3;
  c.specimen.radii_m = {1.0 / 3.0 * 1e-3, 1.2e-3};
  c.specimen.count_fractions = {0.25, 0.75};
  c.specimen.seed = 123456789012345ul;
  c.contact.kn0_N_m = 1234567.0;
  c.contact.stress_dependent = false;
  c.fault.dip_deg = 0.1 + 0.2;  // 0.30000000000000004
  c.fault.snapshot_throws_m = {};
  c.calibration.measured_csv = "data/settlement.csv";
  c.output.checkpoint_every_s = 1e-300;
  validate_experiment(c);
  const std::string text = dump_experiment(c);
  const ExperimentConfig r = parse_experiment(text, "dump.toml");
  const auto body = [](const std::string& t) { return t.substr(t.find("\nname = ")); };
  EXPECT_EQ(body(dump_experiment(r)), body(text));
  EXPECT_EQ(r.name, c.name);
  EXPECT_EQ(r.specimen.radii_m, c.specimen.radii_m);
  EXPECT_EQ(r.specimen.seed, c.specimen.seed);
  EXPECT_EQ(r.fault.dip_deg, c.fault.dip_deg);
  EXPECT_EQ(r.output.checkpoint_every_s, c.output.checkpoint_every_s);
  EXPECT_EQ(fingerprint(r), fingerprint(c));
  // the dump writes floats as floats
  EXPECT_NE(text.find("density_kg_m3 = 1850.0\n"), std::string::npos) << text;
}

TEST(ExperimentToml, FingerprintFollowsThePhysicsOnly) {
  ExperimentConfig a, b;
  EXPECT_EQ(fingerprint(a).size(), 16u);
  b.threads = 8;
  b.name = "other name";
  b.output.dir = "elsewhere";
  b.output.vtk = false;
  b.source_path = "x.toml";
  EXPECT_EQ(fingerprint(a), fingerprint(b));
  b.fault.dip_deg = 45;
  EXPECT_NE(fingerprint(a), fingerprint(b));
  ExperimentConfig c;
  c.specimen.seed = 1;
  EXPECT_NE(fingerprint(a), fingerprint(c));
}

TEST(ExperimentToml, ValidateCatchesCodeBuiltConfigs) {
  ExperimentConfig c;
  c.fault.throw_m = 0;
  try {
    validate_experiment(c, "--throw");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "--throw: 'fault.throw_m' = 0 is out of range: must be > 0 m");
  }
}

TEST(ExperimentToml, LoadFile) {
  const auto dir = std::filesystem::temp_directory_path() / "scarp_test_load_experiment";
  std::filesystem::create_directories(dir);
  const std::string p = (dir / "exp.toml").string();
  {
    std::ofstream(p) << "name = \"file\"\n[fault]\ndip_deg = 45\n";
  }
  const ExperimentConfig c = load_experiment(p);
  EXPECT_EQ(c.source_path, p);
  EXPECT_EQ(c.fault.dip_deg, 45.0);
  {
    std::ofstream(p) << "[calibration]\nmeasured_csv = \"/nonexistent/settle.csv\"\n";
  }
  try {
    load_experiment(p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(p + ":2:16: 'calibration.measured_csv' = "
                                              "'/nonexistent/settle.csv': cannot open the file",
                                          0),
              0u)
        << e.what();
  }
  try {
    load_experiment((dir / "missing.toml").string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.toml: cannot open the experiment file"),
              std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

// The measured-data CSVs an experiment names are read and validated when it is loaded, before
// any stage runs: one line, the key's position, then the CSV's file and line.
TEST(ExperimentToml, LoadRefusesBadMeasuredData) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("scarp_test_measured_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string toml = (dir / "exp.toml").string(), csv = (dir / "data.csv").string();
  // The message of loading an experiment whose `key` (in `table`) names a CSV of `text`.
  const auto error_with = [&](const char* table, const char* key, const std::string& text) {
    std::ofstream(csv, std::ios::binary) << text;
    std::ofstream(toml) << "[" << table << "]\n" << key << " = \"" << csv << "\"\n";
    try {
      load_experiment(toml);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    ADD_FAILURE() << "expected an InputError for " << key << " with:\n" << text;
    return std::string();
  };
  const auto settlements = [&](const std::string& text) {
    return error_with("calibration", "measured_csv", text);
  };
  const auto profiles = [&](const std::string& text) {
    return error_with("output", "measured_profiles_csv", text);
  };
  const std::string s = toml + ":2:16: 'calibration.measured_csv': " + csv;
  const std::string p = toml + ":2:25: 'output.measured_profiles_csv': " + csv;
  const std::pair<std::string, std::string> cases[] = {
      {settlements("g_level,settle_mm\n1,0\n10,0.1\n"),
       s + ":1: missing column 'settlement_mm' (header has: g_level,settle_mm)"},
      {settlements("# measured\ng_level,settle_mm\n1,0\n"),  // the header's own line
       s + ":2: missing column 'settlement_mm' (header has: g_level,settle_mm)"},
      {settlements("g_level,settlement_mm\n1,0\n10,abc\n"),
       s + ":3: column 'settlement_mm': 'abc' is not a number"},
      {settlements("g_level,settlement_mm\n1,0\n10,nan\n"),
       s + ":3: column 'settlement_mm': value is not finite"},
      {settlements("g_level,settlement_mm\n-1,0\n10,0.1\n"),
       s + ":2: column 'g_level': -1 is below 1 (g-levels are >= 1 g)"},
      {settlements("g_level,settlement_mm\n1,0\n40,0.3\n20,0.2\n"),
       s + ":4: column 'g_level': 20 after 40: the g-levels must increase down the file"},
      {settlements("g_level,settlement_mm\n1,0\n"),
       s + ": 1 row of measured settlements; at least two g-levels are needed (the settlements "
           "are relative to the first)"},
      {settlements("g_level,settlement_mm\n1,0\n10\n"),
       s + ":3: expected 2 values, found 1"},
      {settlements(""), s + ": empty file (expected a header line)"},
      {profiles("x_mm,dy_mm,throw_mm\n0,1,2\n"),
       p + ":1: missing column 'g_level' (header has: x_mm,dy_mm,throw_mm)"},
      {profiles("x_mm,dy_mm,throw_mm,g_level\n0,1,2,1\n5,0,-2,1\n"),
       p + ":3: column 'throw_mm': -2 is negative (throws are >= 0 mm)"},
      {profiles("x_mm,dy_mm,throw_mm,g_level\n0,1,2,0.5\n"),
       p + ":2: column 'g_level': 0.5 is below 1 (g-levels are >= 1 g)"},
      {profiles("x_mm,dy_mm,throw_mm,g_level\n0,-nan,2,1\n"),
       p + ":2: column 'dy_mm': value is not finite"},
      {profiles("x_mm,dy_mm,throw_mm,g_level\n0,1 mm,2,1\n"),
       p + ":2: column 'dy_mm': '1 mm' is not a number"},
      {profiles("x_mm,dy_mm,throw_mm,g_level\n"), p + ": no measured profile points (no rows)"},
  };
  for (const auto& [got, want] : cases) {
    EXPECT_EQ(got, want);
    EXPECT_TRUE(one_line(got)) << got;
  }
  // a missing file: named, with the key's position
  std::filesystem::remove(csv);
  std::ofstream(toml) << "[output]\nmeasured_profiles_csv = \"" << csv << "\"\n";
  try {
    load_experiment(toml);
    ADD_FAILURE() << "a missing measured_profiles_csv was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(toml + ":2:25: 'output.measured_profiles_csv' = '" +
                                              csv + "': cannot open the file",
                                          0),
              0u)
        << e.what();
  }
  // both files bad: both reported, in file order
  std::ofstream(csv) << "g_level,settlement_mm\n1,0\n";
  std::ofstream(toml) << "[calibration]\nmeasured_csv = \"" << csv
                      << "\"\n[output]\nmeasured_profiles_csv = \"" << csv << "\"\n";
  try {
    load_experiment(toml);
    ADD_FAILURE() << "bad measured data was accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    const std::size_t nl = m.find('\n');
    ASSERT_NE(nl, std::string::npos) << m;
    EXPECT_EQ(
        m.substr(0, nl).rfind(toml + ":2:16: 'calibration.measured_csv': " + csv + ": 1 row", 0),
        0u)
        << m;
    EXPECT_EQ(m.substr(nl + 1).rfind(toml + ":4:25: 'output.measured_profiles_csv': " + csv +
                                         ":1: missing column 'x_mm'",
                                     0),
              0u)
        << m;
  }
  // good files load, and give what calibration and analysis read
  std::ofstream(csv) << "g_level,settlement_mm,note\n1,0,0\n10,0.15,1\n80,0.7,2\n";
  std::ofstream(toml) << "[calibration]\nmeasured_csv = \"" << csv << "\"\n";
  EXPECT_EQ(load_experiment(toml).calibration.measured_csv, csv);
  const MeasuredSettlements ms = read_measured_settlements(csv);
  EXPECT_EQ(ms.g_level, (std::vector<double>{1, 10, 80}));
  EXPECT_EQ(ms.settlement_mm, (std::vector<double>{0, 0.15, 0.7}));
  std::filesystem::remove_all(dir);
}

TEST(ExperimentToml, DocumentationCoversEveryKey) {
  std::ifstream f(std::string(SCARP_SOURCE_DIR) + "/docs/experiment-file.md");
  ASSERT_TRUE(f) << "docs/experiment-file.md is missing";
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string doc = ss.str();
  const std::string dump = dump_experiment(ExperimentConfig{});
  std::istringstream in(dump);
  std::string line;
  int keys = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == '[') continue;
    const std::string key = line.substr(0, line.find(' '));
    EXPECT_NE(doc.find("`" + key + "`"), std::string::npos) << key << " is not documented";
    ++keys;
  }
  EXPECT_GT(keys, 50);
}

TEST(ExperimentToml, NonAsciiTextIsSafeAndKept) {
  // Every one of these reaches undefined behaviour inside toml++ 3.3 unless worked around
  // (experiment_toml.cpp, toml_swap); the results must be exact.
  const ExperimentConfig c = parse_experiment(
      "# caf\u00e9 \u3001 \ufb30\n"
      "name = \"R\u00e9f \u0416 \u3042 \ue000 \ufefe \U0001F600\"\n"
      "[output]\n"
      "dir = \"\"\"r\u00e9sultats \\\n   \u00e9t\u00e9\"\"\"\n",
      "u.toml");
  EXPECT_EQ(c.name, "R\u00e9f \u0416 \u3042 \ue000 \ufefe \U0001F600");
  EXPECT_EQ(c.output.dir, "r\u00e9sultats \u00e9t\u00e9");
  EXPECT_EQ(parse_experiment(dump_experiment(c), "d.toml").name, c.name);
  EXPECT_EQ(error_of("[fault]\n\"dip_deg\u00e9\" = 1\n"),
            "exp.toml:2:1: unknown key 'fault.dip_deg\u00e9' (did you mean 'dip_deg'?)");
  const std::string after = error_of("[fault]\ndip_deg = 60\u00e9\n");
  EXPECT_EQ(after.rfind("exp.toml:2:13: TOML syntax error: ", 0), 0u) << after;
  EXPECT_NE(after.find("\u00e9"), std::string::npos) << after;  // the real character, not its stand-in
  const std::string cjk = error_of("\u3001 = 1\n");
  EXPECT_EQ(cjk.rfind("exp.toml:1:1: TOML syntax error: ", 0), 0u) << cjk;
  EXPECT_NE(cjk.find("\u3001"), std::string::npos) << cjk;
  const std::string col = error_of("name = \"\u00e9\u00e9\u00e9\" x\n");  // columns count characters
  EXPECT_EQ(col.rfind("exp.toml:1:14: ", 0), 0u) << col;
}

TEST(ExperimentToml, PrivateUseCharactersDoNotBecomeBadCodePoints) {
  // The first workaround swapped the bad code points with U+E000...; a U+E000-U+EBCA in the
  // input then reached toml++ as a bad one (fuzz/corpus/fuzz_experiment/regress_pua_stand_in).
  const std::string lead = error_of("\ueb4b[fq");
  EXPECT_EQ(lead.rfind("exp.toml:1:1: TOML syntax error: ", 0), 0u) << lead;
  EXPECT_NE(lead.find("\ueb4b"), std::string::npos) << lead;
  const std::string key = error_of("[fault]\n\"dip_deg\ue000\" = 1\n");
  EXPECT_EQ(key.rfind("exp.toml:2:1: unknown key 'fault.dip_deg\ue000' (", 0), 0u) << key;
  const ExperimentConfig c = parse_experiment("name = \"\ue000\uebca \U000F0BCB\"\n", "u.toml");
  EXPECT_EQ(c.name, "\ue000\uebca \U000F0BCB");
  // The stand-ins themselves are refused, where they are.
  EXPECT_EQ(error_of("name = \"ok\"\nname2 = \"a\U000F0000\"\n"),
            "exp.toml:2:11: a character from U+F0000 to U+F0BCA (Supplementary Private Use Area) "
            "is not allowed in an experiment file");
  EXPECT_EQ(error_of("# \U000F0BCA\n").rfind("exp.toml:1:3: a character from U+F0000", 0), 0u);
}

TEST(ExperimentToml, StageFingerprintsCoverWhatEachStageDependsOn) {
  const ExperimentConfig base;
  auto fps = [](const ExperimentConfig& c) {
    return std::vector<std::string>{stage_fingerprint(c, Stage::Generate),
                                    stage_fingerprint(c, Stage::Consolidate),
                                    stage_fingerprint(c, Stage::Fault), fingerprint(c)};
  };
  const auto b = fps(base);
  EXPECT_NE(b[0], b[1]);
  EXPECT_NE(b[1], b[2]);
  auto changed = [&](auto edit) {
    ExperimentConfig c = base;
    edit(c);
    const auto f = fps(c);
    std::string s;
    for (int k = 0; k < 4; ++k) s += f[k] != b[k] ? '1' : '0';
    return s;  // generate, consolidate, fault, whole experiment
  };
  EXPECT_EQ(changed([](ExperimentConfig& c) { c.specimen.seed += 1; }), "1111");
  EXPECT_EQ(changed([](ExperimentConfig& c) { c.contact.friction = 0.5; }), "1111");
  EXPECT_EQ(changed([](ExperimentConfig& c) { c.consolidation.rest_tol_m = 2e-6; }), "0111");
  EXPECT_EQ(changed([](ExperimentConfig& c) { c.consolidation.profile_columns = 3; }), "0101");
  EXPECT_EQ(changed([](ExperimentConfig& c) { c.calibration.B_kPa = 5000; }), "0101");
  EXPECT_EQ(changed([](ExperimentConfig& c) { c.calibration.enabled = true; }), "0001");
  EXPECT_EQ(changed([](ExperimentConfig& c) { c.fault.dip_deg = 45; }), "0011");
  // the fault stage's own damping and stiffness scale: beds are shared (issue 15's factors)
  EXPECT_EQ(changed([](ExperimentConfig& c) { c.fault.local_damping = 0.2; }), "0011");
  EXPECT_EQ(changed([](ExperimentConfig& c) { c.fault.kappa_as_at_g = 1; }), "0011");
  EXPECT_EQ(changed([](ExperimentConfig& c) { c.fault.local_damping = -1; }), "0000");
  EXPECT_EQ(changed([](ExperimentConfig& c) { c.fault.wall_friction = 0.73; }), "0011");
  EXPECT_EQ(changed([](ExperimentConfig& c) { c.fault.wall_friction = -1; }), "0000");
  EXPECT_EQ(changed([](ExperimentConfig& c) { c.threads = 7; }), "0000");
  EXPECT_EQ(changed([](ExperimentConfig& c) { c.output.dir = "elsewhere"; }), "0000");
}

// The fingerprints of the default experiment, pinned: a finished stage is found again only by
// its fingerprint, so a change here reruns every stage of every earlier run.  These are the
// values of c4e4133 (before the strength calibration's keys) and later: a key added since is
// left out of them at its default (added_key_at_default).
TEST(ExperimentToml, DefaultFingerprintsAreUnchanged) {
  ExperimentConfig c;
  EXPECT_EQ(fingerprint(c), "7b14177b399a94f5");
  EXPECT_EQ(stage_fingerprint(c, Stage::Generate), "08bad4e3f1243134");
  EXPECT_EQ(stage_fingerprint(c, Stage::Consolidate), "bcdfe1f90bf603b8");
  EXPECT_EQ(stage_fingerprint(c, Stage::Fault), "49ac77c72bd99f13");
  EXPECT_EQ(stage_fingerprint(c, Stage::Biaxial), "15207a83a885ecba");
  // rolling resistance on, another Eq. 2 B
  c.contact.rolling_friction = 0.3;
  c.calibration.B_kPa = 5000;
  EXPECT_EQ(fingerprint(c), "3457cad47dea565e");
  EXPECT_EQ(stage_fingerprint(c, Stage::Consolidate), "3b3654062c5b99e5");
  // the strength keys change nothing while the strength grid is empty
  c.calibration.target_dilation_deg = 10;
  c.calibration.strength_confining_kPa = {50};
  EXPECT_EQ(fingerprint(c), "3457cad47dea565e");
  EXPECT_EQ(stage_fingerprint(c, Stage::Calibrate), stage_fingerprint([] {
              ExperimentConfig d;
              d.contact.rolling_friction = 0.3;
              d.calibration.B_kPa = 5000;
              return d;
            }(), Stage::Calibrate));
}

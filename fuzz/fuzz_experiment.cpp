// libFuzzer target: the experiment-file parser.  Any input must either parse into a valid
// configuration that survives a dump/parse round trip unchanged, or be refused with an
// InputError whose every line starts with the file name.  Anything else (a crash, a sanitizer
// report, another exception) is a bug.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "config/experiment_toml.h"
#include "engine/errors.h"

namespace {
std::string body(const std::string& dump) {  // without the leading comments
  const std::size_t p = dump.find("\nname = ");
  return p == std::string::npos ? dump : dump.substr(p);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const scarp::ExperimentConfig c = scarp::parse_experiment(text, "fuzz.toml");
    const std::string d = scarp::dump_experiment(c);
    const scarp::ExperimentConfig r = scarp::parse_experiment(d, "dump.toml");
    if (body(scarp::dump_experiment(r)) != body(d)) std::abort();  // dump is not faithful
    if (scarp::fingerprint(r) != scarp::fingerprint(c)) std::abort();
    scarp::validate_experiment(r);
  } catch (const scarp::InputError& e) {
    const std::string m = e.what();
    if (m.empty()) std::abort();
    std::size_t at = 0;  // every line names the file
    for (;;) {
      if (m.compare(at, 9, "fuzz.toml") != 0 && m.compare(at, 9, "dump.toml") != 0) std::abort();
      const std::size_t nl = m.find('\n', at);
      if (nl == std::string::npos) break;
      at = nl + 1;
    }
  }
  return 0;
}

// Scenario TOML -> parse_scenario. Properties: a refusal names the input; a scenario that parses
// re-serialises (format_scenario) and re-parses to the same canonical physics text and hash,
// and writing it again gives the same text; a small one builds its particles (or refuses with
// an Error), and a tiny one runs a few steps to a finite state or an error.
#include <toml++/toml.h>

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "fuzz_dem_util.hpp"
#include "mgcd/dem/simulation.hpp"
#include "mgcd/io/scenario.hpp"

namespace {
namespace fs = std::filesystem;
using mgcd::fuzz::kSource;

// [initial] files may only name the files in data/ (and missing ones): no absolute path, no
// "..", so that no input reads a device or a large file elsewhere.
bool initial_file_allowed(std::string_view text) {
  if (text.find("initial") == std::string_view::npos) return true;
  toml::table doc;
  try {
    doc = toml::parse(text);
  } catch (const toml::parse_error&) {
    return true;  // parse_scenario refuses it
  }
  const std::optional<std::string> name = doc["initial"]["file"].value<std::string>();
  if (!name) return true;
  const fs::path p(*name);
  if (p.is_absolute() || name->find("..") != std::string::npos) return false;
  return true;
}

std::uint64_t counted_particles(const mgcd::io::Scenario& sc, bool& by_fraction) {
  std::uint64_t n = 0;
  by_fraction = false;
  for (const auto& sp : sc.species) {
    if (sp.count) n += *sp.count;
    if (sp.volume_fraction) by_fraction = true;
  }
  return sc.initial ? sc.initial->loaded.position.size() : n;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = mgcd::fuzz::as_text(data, size);
  if (!initial_file_allowed(text)) return -1;  // not added to the corpus
  const fs::path base = MGCD_FUZZ_DATA_DIR;
  mgcd::io::Scenario sc;
  try {
    sc = mgcd::io::parse_scenario(text, kSource, base);
  } catch (const mgcd::io::Error& e) {
    // A problem inside an [initial] file is named by that file and its line.
    mgcd::fuzz::check_refusal(e, MGCD_FUZZ_DATA_DIR);
    return 0;
  }
  const std::string written = mgcd::io::format_scenario(sc);
  mgcd::io::Scenario back;
  try {
    back = mgcd::io::parse_scenario(written, kSource, base);
  } catch (const mgcd::io::Error& e) {
    mgcd::fuzz::property_failed("format_scenario's text parses",
                                std::string(e.what()) + "\n--- text:\n" + written);
  }
  MGCD_FUZZ_CHECK(back.canonical == sc.canonical,
                  "canonical text changed:\n" + sc.canonical + "--- after:\n" + back.canonical);
  MGCD_FUZZ_CHECK(back.physics_hash == sc.physics_hash, "physics hash changed");
  MGCD_FUZZ_CHECK(mgcd::io::format_scenario(back) == written, "format_scenario is not stable");

  bool by_fraction = false;
  const std::uint64_t n = counted_particles(sc, by_fraction);
  if (by_fraction || n > 2000) return 0;
  mgcd::dem::InitialState initial;
  try {
    initial = mgcd::io::make_initial_state(sc);
  } catch (const mgcd::io::Error& e) {
    mgcd::fuzz::check_refusal(e);
    return 0;
  }
  MGCD_FUZZ_CHECK(initial.position.size() == n, "particle count differs from the counts");
  MGCD_FUZZ_CHECK(mgcd::dem::validate(initial, sc.params.skin).empty(),
                  "make_initial_state returned a state dem refuses");
  if (n > 200) return 0;
  try {
    mgcd::dem::Simulation sim(sc.params, initial);
    mgcd::fuzz::check_steps_stay_finite(sim, 3);
  } catch (const std::invalid_argument&) {
    // The engine's own refusal (mgcd-pack reports it, exit 2).
  }
  return 0;
}

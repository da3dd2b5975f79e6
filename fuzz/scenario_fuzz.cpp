// libFuzzer target over the scenario parsers (orbit, farm, simulate) through the
// validation-only entry point io::check_scenario: no model, transcription or NLP is built.
// Any input must end in success or awefarm::InputError; every other exception, a crash or a
// sanitizer report is a finding. Corpus: the shipped scenarios/*.toml (run by scripts/sanitize.sh).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string_view>

#include "awefarm/core/error.hpp"
#include "awefarm/io/scenario_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  for (auto kind : {awefarm::io::ScenarioKind::kOrbit, awefarm::io::ScenarioKind::kFarm,
                    awefarm::io::ScenarioKind::kSimulate}) {
    try {
      awefarm::io::check_scenario(text, kind);
    } catch (const awefarm::InputError&) {
      // the expected answer to bad input
    } catch (const std::exception& e) {
      std::fprintf(stderr, "scenario_fuzz: unexpected exception for kind %d: %s\n",
                   static_cast<int>(kind), e.what());
      std::abort();
    }
  }
  return 0;
}

// Fuzz target: the study reader. Any bytes go through the checked JSON parser, the resolution of
// the base case (inline, or a path: it may name any file, which must then be refused as a case),
// the merge patch, the strict reader, validation and the enumeration of the cells; the only
// acceptable failure is a ConfigError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "study_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const bridgemc::Json resolved =
        bridgemc::study::ResolveStudyJson(bridgemc::ParseJsonText(text, "fuzz"), BRIDGEMC_FUZZ_DIR);
    const bridgemc::study::StudyConfig c = bridgemc::study::ParseStudyConfig(resolved);
    const auto cells = bridgemc::study::EnumerateCells(c);
    (void)c.samples_budget();
    for (const auto& cell : cells) (void)bridgemc::study::SampleAr(c, cell, 0);
  } catch (const bridgemc::ConfigError&) {
  }
  return 0;
}

// libFuzzer target: a tracker config as `rrbench track --config` reads it (ReadJsonFile, then
// TrackerFactory with the options of its "type"). Bad input must end in an InputError. A config
// that is accepted must resolve to a config that is accepted again and resolves to itself (the
// resolved config is what `track` writes beside its results and what Make reads back).
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"
#include "fuzz_support.h"
#include "tracker/factory/tracker_factory.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::filesystem::path path = rrbench::fuzz::WorkDir("tracker_config") / "config.json";
  rrbench::fuzz::WriteBytes(path, data, size);
  nlohmann::json resolved;
  try {
    const rrbench::TrackerFactory factory(rrbench::ReadJsonFile(path), path.string());
    resolved = factory.resolved_config();
  } catch (const rrbench::InputError& error) {
    rrbench::fuzz::Rejected(error);
    return 0;
  }
  try {
    const rrbench::TrackerFactory again(resolved, "resolved");
    rrbench::fuzz::Require(again.resolved_config() == resolved, "the resolved config resolves to itself");
  } catch (const rrbench::InputError&) {
    rrbench::fuzz::Require(false, "the resolved config of an accepted config is accepted");
  }
  return 0;
}

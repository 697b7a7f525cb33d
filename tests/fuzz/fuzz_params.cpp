// libFuzzer target: the JSON parameter parser on arbitrary bytes. It may refuse the input with an
// autocage::Error or a JSON error; whatever it accepts must be valid options that survive a round
// trip through options_to_json.
#include <cstdint>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "core/options.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace autocage;
  const std::string text(reinterpret_cast<const char*>(data), size);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    return 0;
  }
  try {
    const PipelineOptions o = options_from_json(j);
    validate_options(o);
    if (options_to_json(options_from_json(options_to_json(o))) != options_to_json(o)) std::abort();
  } catch (const Error&) {
  }
  return 0;
}

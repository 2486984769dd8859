// The YAML config loader on arbitrary text: it may only ever throw ConfigError.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "seamtrack/config/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    seamtrack::config::parse_config(text, "fuzz.yaml");
  } catch (const seamtrack::ConfigError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "parse_config threw something other than ConfigError: %s\n", e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "parse_config threw a non-std exception\n");
    std::abort();
  }
  return 0;
}

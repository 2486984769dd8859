// Every file in tests/data/bad-configs starts with "# error: MESSAGE" ({file}
// stands for its path); loading it must fail with exactly that message.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "seamtrack/config/config.hpp"

namespace fs = std::filesystem;
using namespace seamtrack;

TEST(BadConfigs, EachFailsWithItsExactMessage) {
  const fs::path dir = fs::path(SEAMTRACK_SOURCE_DIR) / "tests/data/bad-configs";
  int n = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    std::ifstream in(entry.path());
    std::string first;
    std::getline(in, first);
    const std::string tag = "# error: ";
    ASSERT_EQ(first.rfind(tag, 0), 0u) << entry.path() << " has no '# error:' line";
    std::string expect = first.substr(tag.size());
    const std::string file = entry.path().string();
    if (auto pos = expect.find("{file}"); pos != std::string::npos) expect.replace(pos, 6, file);
    try {
      config::load_config(file);
      ADD_FAILURE() << entry.path() << " loaded without error";
    } catch (const ConfigError& e) {
      EXPECT_EQ(std::string(e.what()), expect) << entry.path();
    }
    ++n;
  }
  EXPECT_GE(n, 15);
}

#include "counterswarm/common/data_dir.h"

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include <gtest/gtest.h>

namespace counterswarm {
namespace {

// Sets or unsets COUNTERSWARM_DATA_DIR for one test and restores it afterwards.
class DataDirEnv {
 public:
  explicit DataDirEnv(const char* value) {
    if (const char* old = std::getenv("COUNTERSWARM_DATA_DIR")) old_ = old;
    if (value) {
      setenv("COUNTERSWARM_DATA_DIR", value, 1);
    } else {
      unsetenv("COUNTERSWARM_DATA_DIR");
    }
  }
  ~DataDirEnv() {
    if (old_) {
      setenv("COUNTERSWARM_DATA_DIR", old_->c_str(), 1);
    } else {
      unsetenv("COUNTERSWARM_DATA_DIR");
    }
  }

 private:
  std::optional<std::string> old_;
};

TEST(DataDir, TheEnvironmentVariableWins) {
  DataDirEnv env("/nonexistent/counterswarm-data");
  EXPECT_EQ(DataDir(), std::filesystem::path("/nonexistent/counterswarm-data"));
}

TEST(DataDir, AnEmptyVariableIsIgnored) {
  DataDirEnv env("");
  EXPECT_NE(DataDir(), std::filesystem::path(""));
}

TEST(DataDir, ATestInTheBuildTreeFindsTheSourceTreesData) {
  DataDirEnv env(nullptr);
  const std::filesystem::path dir = DataDir();
  EXPECT_TRUE(std::filesystem::exists(dir / "airframes" / "generic_quad.toml")) << dir;
  EXPECT_EQ(dir.filename(), "data") << dir;
}

}  // namespace
}  // namespace counterswarm

#pragma once
// A scratch folder per test: <temp>/runout_<prefix>_<suite>_<test>_<pid>, emptied before the
// test and removed after it, unless the test failed (then it is kept, to look at).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <utility>

namespace runout::test {

class ScratchDirTest : public ::testing::Test {
 protected:
  explicit ScratchDirTest(std::string prefix) : prefix_(std::move(prefix)) {}
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("runout_" + prefix_ + "_" + std::string(info->test_suite_name()) + "_" + info->name() +
            "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) std::filesystem::remove_all(dir_);
  }
  [[nodiscard]] std::filesystem::path path(const std::string& name) const { return dir_ / name; }
  std::filesystem::path dir_;

 private:
  std::string prefix_;
};

}  // namespace runout::test

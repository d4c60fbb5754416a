// `beams study table2|curves|accuracy` and `beams codes design|check`, run as a user runs them:
// the JSON fields the issue names, the files written, and bad input (exit code 2).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "tests/cli_runner.h"

namespace beams {
namespace {

using testing::Lines;
using testing::RunBeams;
using testing::ScratchDir;

TEST(StudyCli, Table2JsonHasTheIssueFields) {
  const testing::CliResult r =
      RunBeams({"study", "table2", "--windows", "3", "--turns", "40", "--format", "json", "--code", "1110"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines = Lines(r.out);
  ASSERT_EQ(lines.size(), 5u);  // Ck, C5, C5b, C5c and the extra code
  const char* expected[] = {"Ck", "C5", "C5b", "C5c", "1110"};
  for (size_t i = 0; i < lines.size(); ++i) {
    const nlohmann::json j = nlohmann::json::parse(lines[i]);
    EXPECT_EQ(j["code"], expected[i]);
    for (const char* column : {"theory", "simulation", "experiment_like"}) {
      ASSERT_TRUE(j.contains(column)) << column;
      EXPECT_TRUE(j[column].contains("bias_w_deg")) << column;
      EXPECT_TRUE(j[column].contains("var_b_max_deg2")) << column;
    }
    ASSERT_TRUE(j.contains("paper"));
    if (i < 4) {
      for (const char* column : {"theory", "simulation", "experiment"})
        EXPECT_TRUE(j["paper"][column].contains("var_b_max_deg2")) << column;
    } else {
      EXPECT_TRUE(j["paper"].is_null());
    }
  }
  // C5's theory column is the paper's: -p0 phi0 = -0.0185 deg.
  const nlohmann::json c5 = nlohmann::json::parse(lines[1]);
  EXPECT_NEAR(c5["theory"]["bias_w_deg"].get<double>(), -0.0185, 5e-5);
  EXPECT_EQ(c5["paper"]["experiment"]["var_b_max_deg2"].get<double>(), 5.49e-3);
}

TEST(StudyCli, Table2TableNamesEveryCode) {
  const testing::CliResult r = RunBeams({"study", "table2", "--windows", "2", "--turns", "20"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* code : {"Ck", "C5", "C5b", "C5c"}) EXPECT_NE(r.out.find(code), std::string::npos);
  EXPECT_TRUE(r.err.empty()) << r.err;  // no progress bar when stderr is not a terminal
}

TEST(StudyCli, CurvesWriteCsvAndPngs) {
  const std::string dir = ScratchDir("study-curves");
  const testing::CliResult r = RunBeams(
      {"study", "curves", "--code", "C5", "--from", "3", "--to", "3.2", "--step", "0.1", "--turns", "30", "-o", dir});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> csv = Lines(testing::ReadText(dir + "/study_C5_ideal.csv"));
  ASSERT_EQ(csv.size(), 4u);  // header + 3 windows
  EXPECT_EQ(csv[0].rfind("window_deg,", 0), 0u);
  for (const char* png : {"_mean_w.png", "_var_b.png", "_var_rf.png", "_mean_b.png"})
    EXPECT_TRUE(std::filesystem::file_size(dir + "/study_C5_ideal" + png) > 1000) << png;
  std::filesystem::remove_all(dir);
}

// the named column of a CSV row.
double Column(const std::string& header, const std::string& row, const std::string& name) {
  std::istringstream h(header), r(row);
  std::string key, value;
  while (std::getline(h, key, ',') && std::getline(r, value, ','))
    if (key == name) return value.empty() ? NAN : std::stod(value);
  ADD_FAILURE() << "no column " << name;
  return NAN;
}

// the exact columns are the closed forms, to rounding: C5 (p0 = 1/6, phi0 one bit) under the
// ideal receiver has mean Phi_w - phi_W = -p0 phi0 at every window (eq. 24), and var Phi_b
// equal to the bound p0 phi0^2 / 6 at 13 and 15 bits (an error on Phi_r excludes one on
// Phi_f) and phi0^2 / 72 at 12 bits (both edges at the same place of an OFF bit: by hand).
TEST(StudyCli, CurvesExactColumnsAreTheClosedForms) {
  constexpr double kRounding = 1e-9;
  const std::string dir = ScratchDir("study-exact");
  auto text = [](double v) {
    std::ostringstream out;
    out.precision(17);
    out << v;
    return out.str();
  };
  auto run = [&](double from_deg, double to_deg, double step_deg) {
    const testing::CliResult r = RunBeams({"study", "curves", "--code", "C5", "--from", text(from_deg), "--to",
                                           text(to_deg), "--step", text(step_deg), "--turns", "2", "-o", dir});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return Lines(testing::ReadText(dir + "/study_C5_ideal.csv"));
  };
  std::vector<std::string> csv = run(1.0, 8.0, 0.37);
  ASSERT_GT(csv.size(), 10u);
  const double bound_deg2 = Column(csv[0], csv[1], "bound_var_b_deg2");
  const double phi0_deg = std::sqrt(36.0 * bound_deg2);  // p0 phi0^2 / 6 with p0 = 1/6
  for (size_t k = 1; k < csv.size(); ++k)
    EXPECT_NEAR(Column(csv[0], csv[k], "exact_bias_w_deg"), -phi0_deg / 6.0, kRounding * phi0_deg) << csv[k];
  // windows of 12, 13, 14 and 15 bits.
  csv = run(12.0 * phi0_deg, 15.0 * phi0_deg, phi0_deg);
  ASSERT_EQ(csv.size(), 5u);
  EXPECT_NEAR(Column(csv[0], csv[1], "exact_var_b_deg2"), phi0_deg * phi0_deg / 72.0, kRounding * bound_deg2);
  EXPECT_NEAR(Column(csv[0], csv[2], "exact_var_b_deg2"), bound_deg2, kRounding * bound_deg2);
  EXPECT_NEAR(Column(csv[0], csv[4], "exact_var_b_deg2"), bound_deg2, kRounding * bound_deg2);
  std::filesystem::remove_all(dir);
}

TEST(StudyCli, AccuracyJson) {
  const testing::CliResult r =
      RunBeams({"study", "accuracy", "--windows", "3", "--turns", "30", "--code", "C5", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(Lines(r.out).at(0));
  for (const char* key : {"bias_b_range_deg", "var_b_max_deg2", "error_deg"}) EXPECT_TRUE(j.contains(key)) << key;
  const double range = j["bias_b_range_deg"], var = j["var_b_max_deg2"], error = j["error_deg"];
  EXPECT_NEAR(error, std::sqrt(var + range * range), 1e-6);
}

TEST(StudyCli, BadInputExitsTwo) {
  const std::string dir = ScratchDir("study-bad");
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"study", "table2", "--windows", "0"},
        {"study", "table2", "--turns", "1"},
        {"study", "table2", "--code", "10a1"},
        {"study", "curves", "--code", "0000"},
        {"study", "curves", "--receiver", "perfect", "-o", dir},
        {"study", "curves", "--from", "5", "--to", "2", "-o", dir},
        {"study", "curves", "--step", "0", "-o", dir},
        {"study", "curves", "-o", dir + "/missing"},
        {"study", "table2", "--scene", dir + "/none.json"},
        {"study"},
        {"codes", "design"},
        {"codes", "design", "--beacons", "0"},
        {"codes", "check", "12"}}) {
    const testing::CliResult r = RunBeams(args);
    EXPECT_EQ(r.exit_code, 2) << args.back() << ": " << r.err;
    EXPECT_FALSE(r.err.empty()) << args.back();
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));  // no partial output
  std::filesystem::remove_all(dir);
}

TEST(CodesCli, DesignSaysThePaperFamilyIsOptimal) {
  const testing::CliResult r = RunBeams({"codes", "design", "--beacons", "5", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["paper_optimal"], true);
  EXPECT_EQ(j["paper"]["bits_needed"], 13);
  EXPECT_FALSE(j["front"].empty());
}

TEST(CodesCli, CheckAcceptsThePaperFamilyAndRefusesDoubleZeros) {
  const testing::CliResult ok = RunBeams({"codes", "check", "C1", "C2", "C3", "C4", "C5"});
  EXPECT_EQ(ok.exit_code, 0) << ok.out << ok.err;
  EXPECT_NE(ok.out.find("111110 repeated"), std::string::npos) << ok.out;
  const testing::CliResult bad = RunBeams({"codes", "check", "C5b", "--format", "json"});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_EQ(nlohmann::json::parse(bad.out)["valid"], false);
  const testing::CliResult same = RunBeams({"codes", "check", "110", "110110"});
  EXPECT_EQ(same.exit_code, 1);
  EXPECT_NE(same.out.find("same loop"), std::string::npos) << same.out;
}

}  // namespace
}  // namespace beams

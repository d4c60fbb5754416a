// The `beams simulate` and `beams decode` commands, run as a user runs them.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <cmath>
#include <map>
#include <sstream>

#include "tests/cli_runner.h"

namespace beams {
namespace {

using testing::Lines;
using testing::RunBeams;
using testing::ScratchDir;
using testing::SourcePath;

const std::string kScene = SourcePath("scenes/eurobot.json");

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

TEST(SimulateCli, JsonLinesHaveTheDocumentedFields) {
  const testing::CliResult r = RunBeams({"simulate", kScene, "--turns", "4", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines = Lines(r.out);
  ASSERT_EQ(lines.size(), 12u);  // 4 turns x 1 robot x 3 beacons
  for (const std::string& line : lines) {
    const nlohmann::json j = nlohmann::json::parse(line);
    for (const char* key : {"turn", "robot", "beacon", "status", "true_deg", "phi_r_deg", "phi_f_deg", "phi_b_deg",
                            "phi_c_deg", "phi_w_deg", "error_deg"})
      EXPECT_TRUE(j.contains(key)) << key << " in " << line;
    EXPECT_EQ(j["status"], "ok");
    // Phi_b is the middle of Phi_r and Phi_f, Phi_w their difference (eqs. 7, 23).
    const double r_deg = j["phi_r_deg"], f_deg = j["phi_f_deg"];
    EXPECT_NEAR(j["phi_b_deg"].get<double>(), (r_deg + f_deg) / 2, 1e-6);
    EXPECT_NEAR(j["phi_w_deg"].get<double>(), f_deg - r_deg, 1e-6);
    // the scene names the default receiver's calibration: the pose uses phi_c, Phi_b less
    // the AGC's bias at the window, 0.1-0.4 deg over the working range (docs/model.md).
    EXPECT_NEAR(j["error_deg"].get<double>(), j["phi_c_deg"].get<double>() - j["true_deg"].get<double>(), 1e-6);
    const double bias_deg = j["phi_b_deg"].get<double>() - j["phi_c_deg"].get<double>();
    EXPECT_GT(bias_deg, 0.1);
    EXPECT_LT(bias_deg, 0.4);
  }
}

TEST(SimulateCli, TableAndCsv) {
  testing::CliResult r = RunBeams({"simulate", kScene, "--turns", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("phi_b_deg"), std::string::npos);
  EXPECT_EQ(Lines(r.out).size(), 7u);
  r = RunBeams({"simulate", kScene, "--turns", "2", "--format", "csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Lines(r.out)[0].rfind("turn,robot,beacon,status,true_deg", 0), 0u);
}

// the numbers of a table column: each has exactly `decimals` decimals.
void ExpectDecimals(const std::vector<std::string>& column, int decimals, const std::string& what) {
  for (const std::string& v : column) {
    const size_t dot = v.find('.');
    ASSERT_NE(dot, std::string::npos) << what << ": " << v;
    EXPECT_EQ(v.size() - dot - 1, static_cast<size_t>(decimals)) << what << ": " << v;
  }
}

// the whitespace-separated cells of a table's lines, by header name.
std::map<std::string, std::vector<std::string>> Columns(const std::string& table) {
  std::map<std::string, std::vector<std::string>> out;
  std::vector<std::string> header;
  for (const std::string& line : Lines(table)) {
    std::istringstream in(line);
    std::vector<std::string> cells;
    for (std::string c; in >> c;) cells.push_back(c);
    if (header.empty()) header = cells;
    else
      for (size_t k = 0; k < header.size() && k < cells.size(); ++k) out[header[k]].push_back(cells[k]);
  }
  return out;
}

TEST(SimulateCli, TableColumnsHaveTheirUnitsDecimalsJsonFullPrecision) {
  // R1 at (1, 0.7) heading 30 deg sees B1 at (-0.062, -0.062): its true bearing, by hand.
  const double true_deg = std::atan2(-0.762, -1.062) * 180.0 / M_PI - 30.0 + 360.0;
  testing::CliResult r = RunBeams({"simulate", kScene, "--turns", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto cols = Columns(r.out);
  for (const char* deg : {"true_deg", "phi_r_deg", "phi_f_deg", "phi_b_deg", "phi_c_deg", "phi_w_deg", "error_deg"}) {
    ASSERT_EQ(cols[deg].size(), 9u) << deg << " (a unit in every header)";
    ExpectDecimals(cols[deg], 4, deg);
  }
  char expected[32];
  std::snprintf(expected, sizeof expected, "%.4f", true_deg);
  EXPECT_EQ(cols["true_deg"][0], expected);
  // JSON: the same bearing to the last bit.
  r = RunBeams({"simulate", kScene, "--turns", "1", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(Lines(r.out)[0])["true_deg"].get<double>(), true_deg, 1e-12);
  // the summary: error mean and sigma in degrees, 4 decimals.
  r = RunBeams({"simulate", kScene, "--turns", "50", "--summary"});
  cols = Columns(r.out);
  ExpectDecimals(cols["mean_err_deg"], 4, "mean_err_deg");
  ExpectDecimals(cols["std_err_deg"], 4, "std_err_deg");
}

TEST(Tables, EveryColumnHasTheDecimalsOfItsUnit) {
  // locate: metres 4, mm 2, degrees 4.
  auto cols = Columns(RunBeams({"locate", kScene, "--turns", "3"}).out);
  for (const char* m : {"x_m", "y_m", "true_x_m", "true_y_m"}) ExpectDecimals(cols[m], 4, m);
  for (const char* mm : {"err_mm", "a_mm", "b_mm"}) ExpectDecimals(cols[mm], 2, mm);
  for (const char* deg : {"head_deg", "true_deg", "ang_deg"}) ExpectDecimals(cols[deg], 4, deg);
  // track's summary.
  const std::string track = RunBeams({"track", SourcePath("scenes/match.json"), "--summary", "--duration", "1"}).out;
  cols = Columns(track.substr(0, track.find("\n\n")));
  for (const char* mm : {"rms_mm", "rot_rms_mm", "max_mm"}) ExpectDecimals(cols[mm], 2, mm);
  for (const char* deg : {"rms_deg", "rot_rms_deg"}) ExpectDecimals(cols[deg], 4, deg);
  // codes check: no "739.200000 us", a variance bound in deg^2 with 6 decimals.
  const testing::CliResult codes = RunBeams({"codes", "check", "C5", "11111111111111111111111110"});
  EXPECT_NE(codes.out.find("a burst of 25 bits (770 us) is outside the receiver's 22-500 us"), std::string::npos)
      << codes.out;
  EXPECT_NE(codes.out.find("p0 0.1667 bound 0.000343 deg2 ok"), std::string::npos) << codes.out;
  EXPECT_EQ(codes.out.find("00000 "), std::string::npos) << codes.out;
}

TEST(SimulateCli, SummaryCountsEveryTurn) {
  const testing::CliResult r = RunBeams({"simulate", kScene, "--turns", "500", "--summary", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines = Lines(r.out);
  ASSERT_EQ(lines.size(), 3u);
  for (const std::string& line : lines) {
    const nlohmann::json j = nlohmann::json::parse(line);
    EXPECT_EQ(j["detections"].get<int>() + j["rejections"].get<int>() + j["misses"].get<int>() + j["wrong"].get<int>(),
              500);
    EXPECT_EQ(j["wrong"], 0);
    EXPECT_LT(std::abs(j["mean_error_deg"].get<double>()), 0.5);
    EXPECT_GT(j["std_error_deg"].get<double>(), 0.0);
  }
}

TEST(SimulateCli, SameSeedSameOutput) {
  const auto a = RunBeams({"simulate", kScene, "--turns", "50", "--format", "csv", "--seed", "9"});
  const auto b = RunBeams({"simulate", kScene, "--turns", "50", "--format", "csv", "--seed", "9"});
  const auto c = RunBeams({"simulate", kScene, "--turns", "50", "--format", "csv", "--seed", "10"});
  EXPECT_EQ(a.out, b.out);
  EXPECT_NE(a.out, c.out);
}

TEST(SimulateCli, CaptureReadBackByDecodeGivesTheSameDetections) {
  const std::string dir = ScratchDir("capture");
  const std::string cap = dir + "/edges.csv";
  const auto sim = RunBeams({"simulate", kScene, "--turns", "20", "--format", "json", "--edges", cap});
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  EXPECT_NE(sim.err.find("wrote " + cap), std::string::npos);
  const auto dec = RunBeams({"decode", cap, "--scene", kScene, "--format", "json"});
  ASSERT_EQ(dec.exit_code, 0) << dec.err;
  // (turn, beacon) -> phi_b from both.
  std::map<std::pair<int, std::string>, double> simulated, decoded;
  for (const std::string& line : Lines(sim.out)) {
    const auto j = nlohmann::json::parse(line);
    if (j["status"] == "ok") simulated[{j["turn"].get<int>(), j["beacon"].get<std::string>()}] = j["phi_b_deg"];
  }
  for (const std::string& line : Lines(dec.out)) {
    const auto j = nlohmann::json::parse(line);
    ASSERT_EQ(j["status"], "ok") << line;
    decoded[{j["turn"].get<int>(), j["beacon"].get<std::string>()}] = j["phi_b_deg"];
  }
  ASSERT_EQ(simulated.size(), 60u);
  ASSERT_EQ(decoded.size(), simulated.size());
  for (const auto& [key, phi] : simulated) EXPECT_DOUBLE_EQ(decoded[key], phi) << key.first << " " << key.second;
  std::filesystem::remove_all(dir);
}

TEST(SimulateCli, HelpExplainsOptionsWithUnits) {
  auto r = RunBeams({"--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("simulate"), std::string::npos);
  EXPECT_NE(r.out.find("decode"), std::string::npos);
  r = RunBeams({"simulate", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--turns"), std::string::npos);
  EXPECT_NE(r.out.find("0.0998 s"), std::string::npos);
  EXPECT_NE(r.out.find("(deg)"), std::string::npos);
}

TEST(SimulateCli, BadSceneIsExitTwoWithTheJsonPath) {
  const std::string dir = ScratchDir("badscene");
  const std::string scene = dir + "/bad.json";
  WriteText(scene, R"({"beacons": [{"x_m": 0, "y_m": 0}, {"x_m": 1, "y_m": 0, "power_mw": -5}]})");
  const std::string cap = dir + "/edges.csv";
  const auto r = RunBeams({"simulate", scene, "--edges", cap});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(scene + ": beacons[1].power_mw: expected a finite number > 0, found -5"), std::string::npos)
      << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_FALSE(std::filesystem::exists(cap));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);  // only bad.json
  std::filesystem::remove_all(dir);
}

TEST(SimulateCli, BadArgumentsAreExitTwo) {
  EXPECT_EQ(RunBeams({"simulate", kScene, "--turns", "0"}).exit_code, 2);
  EXPECT_EQ(RunBeams({"simulate", kScene, "--turns", "abc"}).exit_code, 2);
  EXPECT_EQ(RunBeams({"simulate", kScene, "--format", "xml"}).exit_code, 2);
  EXPECT_EQ(RunBeams({"simulate"}).exit_code, 2);
  EXPECT_EQ(RunBeams({"frobnicate"}).exit_code, 2);
  const auto missing = RunBeams({"simulate", "/nonexistent.json"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("/nonexistent.json: cannot read"), std::string::npos);
  const auto robot = RunBeams({"simulate", kScene, "--robot", "R9", "--edges", "/tmp/x.csv"});
  EXPECT_EQ(robot.exit_code, 2);
  EXPECT_NE(robot.err.find("--robot"), std::string::npos);
}

TEST(SimulateCli, UnwritableOrFullOutput) {
  const auto folder = RunBeams({"simulate", kScene, "--edges", "/nonexistent-dir/edges.csv"});
  EXPECT_EQ(folder.exit_code, 2);
  EXPECT_NE(folder.err.find("/nonexistent-dir/edges.csv"), std::string::npos);
  const auto full = RunBeams({"simulate", kScene, "--turns", "200", "--edges", "/dev/full"});
  EXPECT_EQ(full.exit_code, 1);
  EXPECT_NE(full.err.find("write failed"), std::string::npos) << full.err;
}

TEST(DecodeCli, BadCapturesAreExitTwoWithTheLine) {
  const std::string dir = ScratchDir("badcap");
  const std::string cap = dir + "/cap.csv";
  WriteText(cap, "tick,level\n10,1\n30,0\n20,1\n");
  auto r = RunBeams({"decode", cap, "--scene", kScene});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(cap + ":4: expected ticks in non-decreasing order, found 20 after 30"), std::string::npos)
      << r.err;
  EXPECT_TRUE(r.out.empty());
  WriteText(cap, "10,1\n30,7\n");
  r = RunBeams({"decode", cap, "--scene", kScene});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(cap + ":2: expected a level 0 or 1, found \"7\""), std::string::npos) << r.err;
  r = RunBeams({"decode", dir + "/none.csv", "--scene", kScene});
  EXPECT_EQ(r.exit_code, 2);
  r = RunBeams({"decode", cap});
  EXPECT_EQ(r.exit_code, 2);
  std::filesystem::remove_all(dir);
}


TEST(DecodeCli, LogicAnalyzerExportsDecodeAsTheCaptureTheyRecorded) {
  const std::string sample = SourcePath("docs/samples/");
  const auto beams = RunBeams({"decode", sample + "eurobot-capture.csv", "--scene", kScene, "--format", "csv"});
  ASSERT_EQ(beams.exit_code, 0) << beams.err;
  ASSERT_EQ(Lines(beams.out).size(), 31u);  // the header and 3 beacons x 10 turns
  const auto sigrok = RunBeams({"decode", sample + "eurobot-sigrok.csv", "--scene", kScene, "--format", "csv"});
  ASSERT_EQ(sigrok.exit_code, 0) << sigrok.err;
  EXPECT_EQ(sigrok.out, beams.out);
  // what the conversion did is reported: 25 MHz samples, 40 ns = 0.025 tick off at most.
  EXPECT_NE(sigrok.err.find("logic-analyzer export, column \"logic\": 668 rows, 656 edges; times rounded to 625000 Hz "
                            "ticks, at most 0.025 tick (0.040 us) off; time resolution 0.0250 tick (0.0400 us)"),
            std::string::npos)
      << sigrok.err;
  const auto saleae =
      RunBeams({"decode", sample + "eurobot-saleae.csv", "--scene", kScene, "--format", "csv", "--active-low"});
  ASSERT_EQ(saleae.exit_code, 0) << saleae.err;
  EXPECT_EQ(saleae.out, beams.out);
  // the same export with the wrong polarity decodes no beacon at all.
  const auto inverted = RunBeams({"decode", sample + "eurobot-saleae.csv", "--scene", kScene, "--format", "csv"});
  ASSERT_EQ(inverted.exit_code, 0) << inverted.err;
  EXPECT_EQ(inverted.out.find(",ok,"), std::string::npos);
  const auto bad = RunBeams({"decode", sample + "eurobot-sigrok.csv", "--scene", kScene, "--channel", "D3"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("eurobot-sigrok.csv:5: expected the channel \"D3\" to be one of the logic columns \"logic\""),
            std::string::npos)
      << bad.err;
  EXPECT_TRUE(bad.out.empty());
  EXPECT_EQ(RunBeams({"decode", sample + "eurobot-sigrok.csv", "--scene", kScene, "--time-unit", "fortnight"}).exit_code, 2);
}

// `beams decode -` prints each window as soon as the decoder closes it, while the stream is
// still open (a serial port, `tail -f`): here the first turn's edges and one edge of the
// next turn are written, and B2's window must come out before more is written.
TEST(DecodeCli, AStreamOnStandardInputIsDecodedAsItArrives) {
  std::vector<std::string> edges;
  for (const std::string& line : Lines(testing::ReadText(SourcePath("docs/samples/eurobot-capture.csv"))))
    if (!line.empty() && std::isdigit(static_cast<unsigned char>(line[0]))) edges.push_back(line);
  int to_child[2], from_child[2];
  ASSERT_EQ(::pipe(to_child), 0);
  ASSERT_EQ(::pipe(from_child), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::dup2(to_child[0], 0);
    ::dup2(from_child[1], 1);
    ::close(to_child[1]);
    ::close(from_child[0]);
    ::execl(BEAMS_EXE, BEAMS_EXE, "decode", "-", "--scene", kScene.c_str(), "--format", "csv", "--quiet",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(to_child[0]);
  ::close(from_child[1]);
  // B2's window (the first) ends at tick 17603; the next window starts at 31554.
  std::string written;
  for (const std::string& e : edges) {
    written += e + "\n";
    if (std::stoll(e) >= 31554) break;
  }
  ASSERT_EQ(::write(to_child[1], written.data(), written.size()), static_cast<ssize_t>(written.size()));
  std::string out;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (out.find(",B2,ok,") == std::string::npos && std::chrono::steady_clock::now() < deadline) {
    pollfd p{from_child[0], POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) continue;
    char buf[4096];
    const ssize_t n = ::read(from_child[0], buf, sizeof buf);
    if (n <= 0) break;
    out.append(buf, static_cast<size_t>(n));
  }
  EXPECT_NE(out.find("0,B2,ok,accepted,16419,17603,"), std::string::npos) << out;
  EXPECT_EQ(out.find(",B1,"), std::string::npos) << "B1's window is still open";
  // the rest of the recording, then the end of the stream: everything comes out.
  std::string rest;
  for (size_t i = Lines(written).size(); i < edges.size(); ++i) rest += edges[i] + "\n";
  ASSERT_EQ(::write(to_child[1], rest.data(), rest.size()), static_cast<ssize_t>(rest.size()));
  ::close(to_child[1]);
  char buf[4096];
  for (ssize_t n; (n = ::read(from_child[0], buf, sizeof buf)) > 0;) out.append(buf, static_cast<size_t>(n));
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_NE(out.find("0,B1,ok,accepted,31554,"), std::string::npos) << out;
  EXPECT_EQ(Lines(out).size(), 31u);  // the header and 3 beacons x 10 turns
  ::close(from_child[0]);
}

}  // namespace
}  // namespace beams

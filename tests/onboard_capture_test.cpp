// capture.h: the "tick,level" capture format read as a stream, and its errors.
#include "engine/onboard/capture.h"

#include <gtest/gtest.h>

#include <sstream>

namespace beams {
namespace {

std::vector<Edge> ReadAll(const std::string& text, std::string* error) {
  std::istringstream in(text);
  CaptureReader reader(in, "cap.csv");
  std::vector<Edge> edges;
  Edge e;
  while (reader.Next(&e)) edges.push_back(e);
  *error = reader.error();
  return edges;
}

TEST(Capture, WrittenEdgesReadBack) {
  const std::vector<Edge> edges = {{10, 1}, {30, 0}, {50, 1}, {90, 0}};
  std::ostringstream out;
  WriteCaptureHeader(out, CaptureHeader{625000.0, 62400, "R1"});
  for (const Edge& e : edges) WriteCaptureEdge(out, e);
  std::string error;
  EXPECT_EQ(ReadAll(out.str(), &error), edges);
  EXPECT_EQ(error, "");
}

TEST(Capture, CommentsBlankLinesAndCrlf) {
  std::string error;
  const std::vector<Edge> edges = ReadAll("tick,level\r\n# hello\n\n5,1\r\n9,0\r\n", &error);
  EXPECT_EQ(error, "");
  EXPECT_EQ(edges, (std::vector<Edge>{{5, 1}, {9, 0}}));
}

TEST(Capture, DecreasingTicksAreRefused) {
  std::string error;
  ReadAll("10,1\n5,0\n", &error);
  EXPECT_EQ(error, "cap.csv:2: expected ticks in non-decreasing order, found 5 after 10");
}

TEST(Capture, UnknownLevelsAreRefused) {
  std::string error;
  ReadAll("10,2\n", &error);
  EXPECT_EQ(error, "cap.csv:1: expected a level 0 or 1, found \"2\"");
  ReadAll("10,1\n20,1\n", &error);
  EXPECT_NE(error.find("cap.csv:2: expected levels to alternate"), std::string::npos);
}

TEST(Capture, GarbageIsRefused) {
  std::string error;
  for (const char* text : {"abc\n", "10\n", "-5,1\n", "1,1,1\n", ",1\n", "99999999999999999999999,1\n"}) {
    ReadAll(text, &error);
    EXPECT_NE(error.find("cap.csv:1: expected"), std::string::npos) << text << " -> " << error;
  }
}

}  // namespace
}  // namespace beams

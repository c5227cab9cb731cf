// SPDX-License-Identifier: MIT
// Tests of the scenario CSV format (arms/motion/scenario_csv.hpp).
// Oracles: hand-made inputs for every parser error class (line and field known by
// construction); bit-exact writer -> parser round trips of random keyframes; streams that
// fail in each way a stream can (a directory, a file that did not open, a failing buffer,
// exceptions enabled).
#pragma GCC diagnostic warning "-Wfloat-equal"  // the header must stay clean under it (see package tests)
#include "arms/motion/scenario_csv.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>
#include <fstream>
#include <ios>
#include <streambuf>
#include <utility>

#include "support/random_scenario.hpp"
#include "support/test_config.hpp"

namespace {

using arms::motion::Keyframe;
using arms::motion::ParseStatus;
using arms::motion::Scenario;
using arms::test::random_scenario;

const char* const kHeader = "t,a1x,a1y,a1z,a1h,a2x,a2y,a2z,a3x,a3y,a3z,a4x,a4y,a4z,wheel_rate\n";
const char* const kRow = "0,0.4,0,-0.19,0,0.05,-0.2,-0.25,0.05,0.2,-0.25,0.2,0,0.11,0\n";

std::string row(double t) {
  std::string r = kRow;
  return std::to_string(t) + r.substr(r.find(','));
}

struct ErrorCase {
  std::string text;
  ParseStatus status;
  std::size_t line;
  std::string field;
};

TEST(ScenarioParser, AcceptsCommentsBlanksSpacesAndPlus) {
  const std::string text = "# c\n\n   \n" + std::string(kHeader) + "# mid\n" + " 0 , +0.4,0,-0.19,0,0.05,-0.2,-0.25,0.05,0.2,-0.25,0.2,0,0.11,0\r\n\n" + row(1.5);
  Scenario s;
  const auto r = arms::motion::parse_scenario(text, s);
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s.front().value[0], 0.4);
  EXPECT_EQ(s.back().t, 1.5);
  EXPECT_EQ(s.back().value[2], -0.19);
}

TEST(ScenarioParser, EveryErrorClassGivesLineAndField) {
  const std::string h = kHeader;
  std::string bad_count = kRow;
  bad_count = bad_count.substr(0, bad_count.rfind(','));  // 14 fields: wheel_rate missing
  const std::vector<ErrorCase> cases = {
      {"", ParseStatus::kMissingHeader, 1, ""},
      {"# only a comment\n\n", ParseStatus::kMissingHeader, 3, ""},
      {"\n" + std::string(kRow), ParseStatus::kMissingHeader, 2, ""},
      {"t,a1x,a1y,a1z,a1h,a2x,a2y,a2z,a3x,a3y,a3z,a4x,a4y,a4z,wheel\n" + std::string(kRow), ParseStatus::kUnknownColumn, 1,
       "wheel_rate"},
      {"t,a1x,a1y,a1z,a1h,a2x,a2y,a2z,a3x,a3y,a3z,a4x,a4z,a4y,wheel_rate\n", ParseStatus::kBadHeader, 1, "a4y"},
      {"t,a1x,a1y,a1z,a1h,a2x,a2y,a2z,a3x,a3y,a3z,a4x,a4y,a4z\n", ParseStatus::kBadHeader, 1, "wheel_rate"},
      {"# x\n" + h.substr(0, h.size() - 1) + ",extra\n", ParseStatus::kUnknownColumn, 2, ""},
      {h + row(0) + bad_count + "\n", ParseStatus::kFieldCount, 3, "wheel_rate"},
      {h + std::string(kRow).substr(0, std::string(kRow).size() - 1) + ",1\n", ParseStatus::kFieldCount, 2, ""},
      {h + "0,0.4,0,-0.19,0,0.05,-0.2,abc,0.05,0.2,-0.25,0.2,0,0.11,0\n", ParseStatus::kNotNumeric, 2, "a2z"},
      {h + "0,0.4,0,-0.19,0,0.05,-0.2,1.0x,0.05,0.2,-0.25,0.2,0,0.11,0\n", ParseStatus::kNotNumeric, 2, "a2z"},
      {h + "0,0.4,0,-0.19,0,0.05,-0.2,-0.25,0.05,,-0.25,0.2,0,0.11,0\n", ParseStatus::kNotNumeric, 2, "a3y"},
      {h + row(0) + "\n# c\n" + "1,0.4,0,-0.19,nan,0.05,-0.2,-0.25,0.05,0.2,-0.25,0.2,0,0.11,0\n", ParseStatus::kNotFinite,
       5, "a1h"},
      {h + "0,0.4,0,-0.19,0,0.05,-0.2,-0.25,0.05,0.2,-0.25,0.2,0,0.11,inf\n", ParseStatus::kNotFinite, 2, "wheel_rate"},
      {h + "0,0.4,0,-0.19,0,0.05,-0.2,-0.25,0.05,0.2,-0.25,1e999,0,0.11,0\n", ParseStatus::kNotFinite, 2, "a4x"},
      {h + row(1) + row(1), ParseStatus::kTimeNotIncreasing, 3, "t"},
      {h + row(1) + row(0.5), ParseStatus::kTimeNotIncreasing, 3, "t"},
      {h + "# nothing\n", ParseStatus::kNoKeyframes, 3, ""},
  };
  for (const ErrorCase& c : cases) {
    Scenario s;
    const auto r = arms::motion::parse_scenario(c.text, s);
    EXPECT_EQ(r.status, c.status) << c.text << " -> " << r.message();
    EXPECT_EQ(r.line, c.line) << c.text << " -> " << r.message();
    EXPECT_EQ(std::string(r.field), c.field) << c.text << " -> " << r.message();
    EXPECT_TRUE(s.empty());
    EXPECT_NE(r.message().find("line " + std::to_string(c.line)), std::string::npos);
  }
}

TEST(ScenarioParser, WriterRoundTripIsBitExact) {
  std::mt19937_64 rng(arms::test::kSeed + 1);
  const long n = arms::test::scaled(200);
  for (long i = 0; i < n; ++i) {
    const Scenario s = random_scenario(rng, 1 + static_cast<std::size_t>(i % 40), i % 2 == 0);
    const std::string text = arms::motion::to_csv(s, "a comment\n\nsecond line");
    Scenario back;
    const auto r = arms::motion::parse_scenario(text, back);
    ASSERT_TRUE(r.ok()) << r.message();
    ASSERT_TRUE(back == s);  // operator== compares the doubles exactly
    std::istringstream in(text);
    Scenario again;
    ASSERT_TRUE(arms::motion::parse_scenario(in, again).ok());
    ASSERT_TRUE(again == s);
  }
}

TEST(ScenarioParser, KeyframesTheScenarioRefusesGiveLineAndField) {
  const std::string h = kHeader;
  const std::vector<ErrorCase> cases = {
      {h + "0,0.4,0,-0.19,0,0.05,-0.2,-0.25,0.05,0.2,-0.25,1e151,0,0.11,0\n", ParseStatus::kOutOfRange, 2, "a4x"},
      {h + "2e150,0.4,0,-0.19,0,0.05,-0.2,-0.25,0.05,0.2,-0.25,0.2,0,0.11,0\n", ParseStatus::kOutOfRange, 2, "t"},
      // 0 to 1e140 rad/s of wheel rate in 1e-11 s.
      {h + row(0) + "# steep\n" + "1e-11,0.4,0,-0.19,0,0.05,-0.2,-0.25,0.05,0.2,-0.25,0.2,0,0.11,1e140\n",
       ParseStatus::kSlopeTooLarge, 4, "wheel_rate"},
      // 0 to 1e308 in 1e-10 s: beyond the magnitude bound (checked before the slope).
      {h + row(0) + "1e-10,0.4,0,-0.19,1e308,0.05,-0.2,-0.25,0.05,0.2,-0.25,0.2,0,0.11,0\n", ParseStatus::kOutOfRange,
       3, "a1h"},
  };
  for (const ErrorCase& c : cases) {
    Scenario s;
    const auto r = arms::motion::parse_scenario(c.text, s);
    EXPECT_EQ(r.status, c.status) << c.text << " -> " << r.message();
    EXPECT_EQ(r.line, c.line) << c.text << " -> " << r.message();
    EXPECT_EQ(std::string(r.field), c.field) << c.text << " -> " << r.message();
    EXPECT_TRUE(s.empty());
  }
}

// A buffer that hands out `text` and then fails the way a device does: its underflow() throws.
class FailingBuffer : public std::streambuf {
 public:
  explicit FailingBuffer(std::string text) : text_(std::move(text)) {
    setg(text_.data(), text_.data(), text_.data() + text_.size());
  }

 protected:
  int_type underflow() override { throw std::ios_base::failure("device error"); }

 private:
  std::string text_;
};

TEST(ScenarioParser, ReadErrorsAreStatusesNeverExceptions) {
  const std::string dir = ::testing::TempDir();
  for (const bool exceptions : {false, true}) {
    // A directory opened as a file: libstdc++'s file buffer throws from underflow().
    std::ifstream in(dir);
    if (exceptions) in.exceptions(std::ios_base::badbit | std::ios_base::failbit | std::ios_base::eofbit);
    Scenario s;
    arms::motion::ParseResult r;
    EXPECT_NO_THROW(r = arms::motion::parse_scenario(in, s)) << dir;
    EXPECT_EQ(r.status, ParseStatus::kStreamError) << r.message();
    EXPECT_EQ(r.line, 1u);
    EXPECT_NE(r.message().find("read error"), std::string::npos) << r.message();
    EXPECT_TRUE(s.empty());
    // A file that did not open.
    std::ifstream missing(dir + "/no such file.csv");
    if (exceptions) missing.exceptions(std::ios_base::badbit);
    EXPECT_NO_THROW(r = arms::motion::parse_scenario(missing, s));
    EXPECT_EQ(r.status, ParseStatus::kStreamError);
    // A device that fails after two lines: the error is on line 3.
    FailingBuffer buffer(std::string(kHeader) + row(0));
    std::istream device(&buffer);
    if (exceptions) device.exceptions(std::ios_base::badbit);
    EXPECT_NO_THROW(r = arms::motion::parse_scenario(device, s));
    EXPECT_EQ(r.status, ParseStatus::kStreamError);
    EXPECT_EQ(r.line, 3u);
    EXPECT_TRUE(s.empty());
  }
  // A good stream with exceptions enabled: parsed, and the caller's mask is kept where it can be.
  std::istringstream good(std::string(kHeader) + row(0));
  good.exceptions(std::ios_base::badbit);
  Scenario s;
  EXPECT_TRUE(arms::motion::parse_scenario(good, s).ok());
  EXPECT_EQ(s.size(), 1u);
  EXPECT_EQ(good.exceptions(), std::ios_base::badbit);
}

// The stream reader reads the same bytes as the text reader: leading white space the line trimming
// does not remove (\v, \f, \n before a comment or the header) must reach the text parser unchanged
// (libstdc++ skipped it in `in >> &buffer`; found by fuzz_scenario).
TEST(ScenarioParser, StreamAndTextReadersAgreeOnLeadingWhiteSpace) {
  for (const char* lead : {"\v", "\f", "\n", " ", "\t", "\v# c\n", "\f\n\v"}) {
    const std::string text = std::string(lead) + "# seed\n" + kHeader + row(0) + row(1);
    Scenario from_text, from_stream;
    const auto rt = arms::motion::parse_scenario(std::string_view(text), from_text);
    std::istringstream in(text);
    const auto rs = arms::motion::parse_scenario(in, from_stream);
    EXPECT_EQ(rt.ok(), rs.ok()) << "lead " << static_cast<int>(lead[0]);
    EXPECT_EQ(rt.status, rs.status);
    EXPECT_EQ(rt.line, rs.line);
    EXPECT_TRUE(from_text == from_stream);
  }
}

TEST(ScenarioParser, EveryStatusHasADistinctName) {
  std::set<std::string> names;
  for (int i = 0; i <= static_cast<int>(ParseStatus::kSlopeTooLarge); ++i) {
    names.insert(arms::motion::to_string(static_cast<ParseStatus>(i)));
  }
  EXPECT_EQ(names.size(), static_cast<std::size_t>(ParseStatus::kSlopeTooLarge) + 1);
  EXPECT_EQ(names.count("unknown"), 0u);
}
}  // namespace

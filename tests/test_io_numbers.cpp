// The text readers' number parsing: the in-place fast path gives the same bits as std::from_chars (correctly
// rounded), and the scanner's in-place numbers match its tokens parsed whole.
#include <gtest/gtest.h>

#include <charconv>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "io/text_scanner.hpp"
#include "robicp/util/random.hpp"

using namespace robicp;
using namespace robicp::io_detail;

namespace {
std::uint32_t bits_of(float f) {
  std::uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

// from_chars' float for a token parse_float accepts (its leading '+' dropped).
float reference_float(std::string_view t) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  float f = 0;
  std::from_chars(t.data(), t.data() + t.size(), f);
  return f;
}

// "[-]<int digits>.<frac digits>" from random digits.
std::string random_decimal(Rng& rng, int int_digits, int frac_digits) {
  std::string s = rng.next() % 2 ? "-" : "";
  for (int i = 0; i < int_digits; ++i) s += static_cast<char>('0' + rng.next() % 10);
  if (frac_digits > 0) s += '.';
  for (int i = 0; i < frac_digits; ++i) s += static_cast<char>('0' + rng.next() % 10);
  return s;
}
}  // namespace

TEST(IoNumbers, PlainDecimalsAreBitIdenticalToFromChars) {
  Rng rng(7);
  for (int n = 0; n < 2000000; ++n) {
    const int int_digits = 1 + static_cast<int>(rng.next() % 9);
    const int frac_digits = static_cast<int>(rng.next() % 15);
    const std::string t = random_decimal(rng, int_digits, frac_digits);
    float f = 0;
    ASSERT_TRUE(parse_float(t, f)) << t;
    ASSERT_EQ(bits_of(f), bits_of(reference_float(t))) << t;
  }
}

// Halfway cases (2^24 + 1 lies between two floats), limits of the fast path and forms it leaves to from_chars.
TEST(IoNumbers, EdgeCasesMatchFromChars) {
  const char* const tokens[] = {"16777217",  "16777219",           "33554435",         "0",
                                "-0",        "-0.0",               "0.0000000000000000000001",
                                "9007199254740991", "9007199254740993", "90071992547409930", "1.00000005960464477",
                                "0.1",       "0.3",                "-3.79521",          "0.0131325",
                                "1e5",       "1.5E-3",             "+2.5",              "1.",
                                ".5",        "123456789012345678901234567890", "3.4028235e38", "1e-45",
                                "0.00000000000000000000000123"};
  for (const char* t : tokens) {
    float f = 0;
    ASSERT_TRUE(parse_float(t, f)) << t;
    EXPECT_EQ(bits_of(f), bits_of(reference_float(t))) << t;
  }
  float f = 0;
  ASSERT_TRUE(parse_float("340282356779733661637539395458142568448", f));  // past FLT_MAX: saturates
  EXPECT_EQ(f, std::numeric_limits<float>::infinity());
  for (const char* bad : {"", "-", "+-1", "1.5x", "1..5", "--1", "0x10", "1 2"}) EXPECT_FALSE(parse_float(bad, f)) << bad;
}

TEST(IoNumbers, ScannerNumbersInPlaceMatchTokens) {
  const std::string text = "1.5 -2 3.25e2\n+4 nan  x1 16777217\n\n0.1\t7 12345678901234567890123 8";
  TextScanner tokens(text, "a.vtk"), numbers(text, "a.vtk");
  std::string_view t, u;
  while (tokens.next_token(t)) {
    float expected = 0, got = 0;
    const bool is_number = parse_float(t, expected);
    const TextScanner::Scan s = numbers.next_float(got, u);
    ASSERT_EQ(s, is_number ? TextScanner::Scan::Number : TextScanner::Scan::NotNumber) << t;
    if (is_number)
      EXPECT_TRUE(bits_of(got) == bits_of(expected) || (got != got && expected != expected)) << t;
    else
      EXPECT_EQ(u, t);
    EXPECT_EQ(numbers.line(), tokens.line()) << t;
  }
  float f;
  EXPECT_EQ(numbers.next_float(f, u), TextScanner::Scan::End);
  EXPECT_EQ(numbers.line(), tokens.line());
}

TEST(IoNumbers, ScannerWholeNumbersInPlaceMatchTokens) {
  const std::string text = "1 24986\n+3 007 -4 5x 18446744073709551615 18446744073709551616 99999999999999999999\n";
  TextScanner tokens(text, "a.vtk"), numbers(text, "a.vtk");
  std::string_view t, u;
  while (tokens.next_token(t)) {
    std::uint64_t expected = 0, got = 0;
    const bool is_number = parse_uint(t, expected);
    ASSERT_EQ(numbers.next_uint(got, u), is_number ? TextScanner::Scan::Number : TextScanner::Scan::NotNumber) << t;
    if (is_number) EXPECT_EQ(got, expected) << t;
    EXPECT_EQ(numbers.line(), tokens.line()) << t;
  }
  std::uint64_t v = 0;
  EXPECT_TRUE(parse_uint("18446744073709551615", v));
  EXPECT_EQ(v, 18446744073709551615ull);
  EXPECT_FALSE(parse_uint("18446744073709551616", v));
}

// Scalar traits: exact parsing, correctly rounded conversions, output formats.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include "test_main.hpp"

#include <cfloat>
#include <cmath>

using namespace enrich;

TEST_CASE("parse_rational reads integers, fractions and decimals exactly") {
  CHECK(*parse_rational("3") == Rational(3));
  CHECK(*parse_rational("-3") == Rational(-3));
  CHECK(*parse_rational("+1/3") == Rational(1, 3));
  CHECK(*parse_rational("-2/4") == Rational(-1, 2));
  CHECK(*parse_rational("0.1") == Rational(1, 10));
  CHECK(*parse_rational("0.45") == Rational(9, 20));  // leading zero: decimal, not octal
  CHECK(*parse_rational("045") == Rational(45));
  CHECK(*parse_rational("2.5e-3") == Rational(1, 400));
  CHECK(*parse_rational("1E+2") == Rational(100));
  CHECK(*parse_rational(".5") == Rational(1, 2));
  CHECK(*parse_rational("5.") == Rational(5));
  CHECK(*parse_rational("010/08") == Rational(5, 4));
}

TEST_CASE("parse_rational refuses malformed text") {
  for (const char* bad : {"", "-", "1/0", "1/", "/2", "a", "1.2.3", "1e", "1e+", "0x10", "1/2/3",
                          "nan", "inf", " 1", "1 ", "1e99999", "1e-4001", "1,5"})
    CHECK_MESSAGE(!parse_rational(bad), bad);
}

TEST_CASE("conversions to double are correctly rounded, subnormals included") {
  CHECK(round_to_double(Rational(1, 10)) == 0.1);
  CHECK(round_to_double(Rational(1, 3)) == 1.0 / 3.0);
  CHECK(round_to_double(Rational(-2, 3)) == -2.0 / 3.0);
  // 1 + 2^-53 is a tie between 1 and 1 + 2^-52: ties go to even (1).
  const Rational two53 = Rational(Integer(1) << 53);
  CHECK(round_to_double(Rational(1) + Rational(1) / two53) == 1.0);
  CHECK(round_to_double(Rational(1) + Rational(3) / two53) == 1.0 + 2 * DBL_EPSILON);
  // Subnormal: 3/2 · 2^-1074 is a tie between 1 and 2 times 2^-1074: even is 2.
  const Rational tiny = Rational(1) / Rational(Integer(1) << 1074);
  CHECK(round_to_double(tiny * Rational(3, 2)) == 2 * std::numeric_limits<double>::denorm_min());
  CHECK(round_to_double(tiny * Rational(5, 4)) == std::numeric_limits<double>::denorm_min());
  CHECK(round_to_double(tiny / 4) == 0.0);
  CHECK(std::isinf(round_to_double(Rational(Integer(1) << 1100))));
}

TEST_CASE("every finite binary float converts exactly to a rational and back") {
  for (double v : {0.1, -1.0 / 3.0, 1e-310, 1e300, 0.0, 123.456})
    CHECK(round_to_double(exact_rational(v)) == v);
  const long double lv = 1.0L / 3.0L;
  CHECK(round_to_long_double(exact_rational(lv)) == lv);
  MpfrPrecisionScope scope(200);
  const Mpfr third = Mpfr(1) / Mpfr(3);
  CHECK(round_to_mpfr(exact_rational(third)) == third);
}

TEST_CASE("MPFR precision: Boost counts decimal digits, so bits are rounded up and reported") {
  MpfrPrecisionScope a(128);
  CHECK(a.bits() == 128);
  CHECK(mpfr_bits() == 128);
  CHECK(Eigen::NumTraits<Mpfr>::digits() == 128);
  {
    MpfrPrecisionScope b(256);
    CHECK(b.bits() >= 256);
    CHECK(b.bits() <= 258);
    CHECK(Mpfr(1) + ScalarTraits<Mpfr>::epsilon() > Mpfr(1));
    CHECK(Mpfr(1) + ScalarTraits<Mpfr>::epsilon() / 4 == Mpfr(1));
  }
  CHECK(mpfr_bits() == 128);
}

TEST_CASE("JSON forms: exact n/d strings, round-trip doubles, enough MPFR digits") {
  CHECK(ScalarTraits<Rational>::to_json(Rational(-6, 4)) == "-3/2");
  CHECK(ScalarTraits<Rational>::to_json(Rational(5)) == "5");
  const double v = 0.1;
  CHECK(nlohmann::json::parse(ScalarTraits<double>::to_json(v).dump()).get<double>() == v);
  MpfrPrecisionScope scope(128);
  const Mpfr third = Mpfr(1) / Mpfr(3);
  const std::string text = ScalarTraits<Mpfr>::to_json(third).get<std::string>();
  CHECK(Mpfr(text) == third);
}

// Study engine: random streams, inverse normal CDF, distributions, Sobol points and designs.
#include <array>
#include <algorithm>
#include <boost/random/sobol.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <set>

#include "towsim/study/design.hpp"
#include "towsim/study/distribution.hpp"
#include "towsim/study/rng.hpp"
#include "towsim/study/sobol.hpp"

using namespace towsim::study;
using Catch::Matchers::Contains;

namespace {

// Each of the n equal-probability strata floor(F(x) n) holds exactly one of the values.
bool one_per_stratum(const std::vector<double>& probabilities) {
  const std::size_t n = probabilities.size();
  std::vector<int> hits(n, 0);
  for (double p : probabilities) {
    const double s = std::floor(p * static_cast<double>(n));
    if (!(s >= 0.0 && s < static_cast<double>(n))) return false;
    ++hits[static_cast<std::size_t>(s)];
  }
  return std::all_of(hits.begin(), hits.end(), [](int h) { return h == 1; });
}

std::vector<double> column(const CaseTable& t, std::size_t j) {
  std::vector<double> c;
  for (const auto& row : t.rows) c.push_back(row[j]);
  return c;
}

std::vector<Factor> sampled_factors() {
  return {{"speed", {}, Distribution::normal(3.0, 0.5)},
          {"cable_length", {}, Distribution::uniform(100.0, 400.0)},
          {"drag", {}, Distribution::lognormal(1.2, 0.2)},
          {"depth", {}, Distribution::truncated_normal(50.0, 20.0, 10.0, 60.0)}};
}

}  // namespace

TEST_CASE("Philox4x64-10 matches the Random123 known-answer vectors", "[study]") {
  // kat_vectors of Random123 1.09: philox4x64 10 <counter> <key> <result>.
  CHECK(philox4x64_block({0, 0, 0, 0}, {0, 0}) ==
        std::array<std::uint64_t, 4>{0x16554d9eca36314cull, 0xdb20fe9d672d0fdcull,
                                     0xd7e772cee186176bull, 0x7e68b68aec7ba23bull});
  const std::uint64_t f = ~std::uint64_t{0};
  CHECK(philox4x64_block({f, f, f, f}, {f, f}) ==
        std::array<std::uint64_t, 4>{0x87b092c3013fe90bull, 0x438c3c67be8d0224ull,
                                     0x9cc7d7c69cd777b6ull, 0xa09caebf594f0ba0ull});
  CHECK(philox4x64_block({0x243f6a8885a308d3ull, 0x13198a2e03707344ull, 0xa4093822299f31d0ull,
                          0x082efa98ec4e6c89ull},
                         {0x452821e638d01377ull, 0xbe5466cf34e90c6cull}) ==
        std::array<std::uint64_t, 4>{0xa528f45403e61d95ull, 0x38c72dbd566e9788ull,
                                     0xa5a1610e72fd18b5ull, 0x57bd43b5e52b7fe6ull});
}

TEST_CASE("Stream: documented key/counter layout, reproducible, order independent", "[study]") {
  SECTION("Stream(0, 0, 0) starts with the all-zero known answer") {
    Stream s(0, 0, 0);
    CHECK(s.next_u64() == 0x16554d9eca36314cull);
    CHECK(s.next_u64() == 0xdb20fe9d672d0fdcull);
    CHECK(s.next_u64() == 0xd7e772cee186176bull);
    CHECK(s.next_u64() == 0x7e68b68aec7ba23bull);
  }
  SECTION("key = {seed, case}, counter = {stream, block, 0, 0}") {
    Stream s(2024, 7, 3);
    for (std::uint64_t block = 0; block < 3; ++block) {
      const auto expected = philox4x64_block({3, block, 0, 0}, {2024, 7});
      for (int lane = 0; lane < 4; ++lane) CHECK(s.next_u64() == expected[lane]);
    }
    Stream u(2024, 7, 3);
    CHECK(u.uniform() ==
          static_cast<double>(philox4x64_block({3, 0, 0, 0}, {2024, 7})[0] >> 11) * 0x1.0p-53);
  }
  SECTION("interleaving streams does not change them") {
    std::vector<std::uint64_t> alone;
    Stream a(1, 2, 3);
    for (int i = 0; i < 10; ++i) alone.push_back(a.next_u64());
    Stream b(1, 2, 3), other(1, 2, 4);
    for (int i = 0; i < 10; ++i) {
      other.next_u64();
      CHECK(b.next_u64() == alone[i]);
    }
  }
  SECTION("each key component changes the stream") {
    const std::uint64_t x = Stream(1, 2, 3).next_u64();
    CHECK(Stream(9, 2, 3).next_u64() != x);
    CHECK(Stream(1, 9, 3).next_u64() != x);
    CHECK(Stream(1, 2, 9).next_u64() != x);
  }
  SECTION("uniform() in (0, 1) with mean 1/2; below() in range and balanced") {
    Stream s(42, 0, 0);
    double sum = 0.0, lo = 1.0, hi = 0.0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
      const double u = s.uniform();
      sum += u;
      lo = std::min(lo, u);
      hi = std::max(hi, u);
    }
    CHECK(lo > 0.0);
    CHECK(hi < 1.0);
    CHECK(sum / n == Approx(0.5).margin(0.003));
    std::vector<int> counts(7, 0);
    for (int i = 0; i < 70000; ++i) {
      const std::uint64_t k = s.below(7);
      REQUIRE(k < 7);
      ++counts[k];
    }
    for (int c : counts) CHECK(std::abs(c - 10000) < 500);
    CHECK_THROWS_AS(s.below(0), std::invalid_argument);
  }
}

TEST_CASE("inverse normal CDF (Boost.Math) against high-precision values", "[study]") {
  // Phi^-1 of the double p, computed with mpmath at 420 digits.
  const std::vector<std::pair<double, double>> known = {
      {0.975, 1.9599639845400538556},        {1e-10, -6.3613409024040561991},
      {0.025, -1.9599639845400542118},       {1e-300, -37.047096299361199237},
      {0.999999, 4.7534243088170877657},     {0.1, -1.2815515655446004353},
      {0.3, -0.52440051270804081597},        {0.6, 0.25334710313579974132},
      {0.02425, -1.9729610513118848376},     {0.97575, 1.9729610513118849594},
      {1e-50, -14.933337534788488981},       {0.925, 1.4395314709384562291},
      {0.075, -1.4395314709384559349},       {1.3887943864964021e-11, -6.6579046435011035837},
      {0.5000001, 2.5066282733116483012e-7}, {1e-05, -4.2648907939228246102},
  };
  for (const auto& [p, z] : known) {
    INFO("p = " << p);
    CHECK(std::fabs(inverse_normal_cdf(p) - z) <= 1e-12 * std::fabs(z));
  }
  CHECK(std::fabs(inverse_normal_cdf(0.975) - 1.959963984540054) <= 1e-12 * 1.96);
  CHECK(inverse_normal_cdf(0.5) == 0.0);
  CHECK(inverse_normal_cdf(0.0) == -std::numeric_limits<double>::infinity());
  CHECK(inverse_normal_cdf(1.0) == std::numeric_limits<double>::infinity());
  CHECK_THROWS_AS(inverse_normal_cdf(-0.1), std::invalid_argument);
  CHECK_THROWS_AS(inverse_normal_cdf(std::nan("")), std::invalid_argument);
  // Round trip through the CDF across the central and both tail regions; Phi amplifies the
  // relative error of z by about z^2.
  for (double p : {1e-200, 1e-20, 1e-3, 0.2, 0.45, 0.55, 0.8, 0.999}) {
    INFO("p = " << p);
    const double z = inverse_normal_cdf(p);
    CHECK(normal_cdf(z) == Approx(p).epsilon(1e-15 * (1.0 + z * z)));
  }
}

TEST_CASE("Boost.Math quantiles give the values of the hand-written AS 241 code they replaced", "[study]") {
  // Printed by towsim c98db68 (AS 241 and the quantiles built on it) at 17 digits. AS 241 is accurate to
  // about 1e-16 and Boost.Math to a few ulp: they agree to 1e-15 relative (and 1e-15 absolute near 0),
  // so a study's samples move by at most that.
  const std::vector<std::pair<double, double>> phi_inv = {
      {1e-300, -37.047096299361201},      {9.9999999999999995e-21, -9.2623400897984052},
      {1e-10, -6.3613409024040557},       {1.0000000000000001e-05, -4.2648907939228256},
      {0.001, -3.0902323061678132},       {0.024250000000000001, -1.9729610513118845},
      {0.074999999999999997, -1.4395314709384557}, {0.29999999999999999, -0.52440051270804067},
      {0.5, 0},                           {0.59999999999999998, 0.25334710313579978},
      {0.92500000000000004, 1.4395314709384559},   {0.97575000000000001, 1.9729610513118847},
      {0.999, 3.0902323061678132},        {0.99999999989999999, 6.3613408896974208},
      {0.99999999999999989, 8.2095361516013856}};
  const auto close = [](double a, double b) { return std::fabs(a - b) <= 1e-15 * std::max(1.0, std::fabs(b)); };
  for (const auto& [p, z] : phi_inv) {
    INFO("p = " << p << ": " << inverse_normal_cdf(p) << " vs " << z);
    CHECK(close(inverse_normal_cdf(p), z));
  }
  // u; normal(2, 0.5); lognormal(median 3, sigma 0.4); truncated_normal(0.2, 0.03, 0.15, 0.3);
  // truncated_normal(0, 1, 4, inf) (far in the upper tail).
  const std::vector<std::array<double, 5>> quantiles = {
      {9.9999999999999998e-13, -1.5172419126505661, 0.17993110678258839, 0.15000000000028701, 4.0000000000002363},
      {0.01, 0.83682606297957962, 1.1830231326738525, 0.15266662039641027, 4.0023777981365249},
      {0.25, 1.6627551249019592, 2.2906059477984608, 0.18302340760040839, 4.0675654738433114},
      {0.5, 2, 3, 0.20178180432615728, 4.1611042785978807},
      {0.75, 2.3372448750980408, 3.9290913431225691, 0.22134626094601947, 4.3167320295267357},
      {0.98999999999999999, 3.1631739370204204, 7.6076280771098066, 0.26985038347337453, 4.9807372809682446},
      {0.99999999999900002, 5.5172434550239178, 50.019206050734411, 0.29999999998148658, 8.3588341509558735}};
  const Distribution n = Distribution::normal(2.0, 0.5), ln = Distribution::lognormal(3.0, 0.4),
                     tn = Distribution::truncated_normal(0.2, 0.03, 0.15, 0.3),
                     tail = Distribution::truncated_normal(0.0, 1.0, 4.0, std::numeric_limits<double>::infinity());
  for (const auto& q : quantiles) {
    INFO("u = " << q[0]);
    CHECK(close(n.quantile(q[0]), q[1]));
    CHECK(close(ln.quantile(q[0]), q[2]));
    CHECK(close(tn.quantile(q[0]), q[3]));
    CHECK(std::fabs(tail.quantile(q[0]) - q[4]) <= 1e-12 * q[4]);  // the tail's Phi(4) loses digits
  }
}

TEST_CASE("distributions: median, mean, bounds, quantile/CDF consistency", "[study]") {
  SECTION("quantile(0.5) is the median") {
    CHECK(Distribution::uniform(2.0, 6.0).quantile(0.5) == 4.0);
    CHECK(Distribution::normal(3.0, 2.0).quantile(0.5) == 3.0);
    CHECK(Distribution::lognormal(5.0, 0.3).quantile(0.5) == Approx(5.0).epsilon(1e-15));
    CHECK(Distribution::truncated_normal(1.0, 2.0, -3.0, 5.0).quantile(0.5) ==
          Approx(1.0).epsilon(1e-14));
    CHECK(Distribution::discrete({3.0, 1.0, 2.0}).quantile(0.5) == 2.0);
  }
  SECTION("means") {
    CHECK(Distribution::uniform(2.0, 6.0).mean() == 4.0);
    CHECK(Distribution::lognormal(5.0, 0.3).mean() == Approx(5.0 * std::exp(0.045)));
    CHECK(Distribution::truncated_normal(1.0, 2.0, -3.0, 5.0).mean() == Approx(1.0));
    const double inf = std::numeric_limits<double>::infinity();
    CHECK(Distribution::truncated_normal(0.0, 1.0, 0.0, inf).mean() ==
          Approx(std::sqrt(2.0 / std::numbers::pi)).epsilon(1e-14));
    CHECK(Distribution::discrete({1.0, 2.0, 4.0}, {1.0, 0.0, 3.0}).mean() == 3.25);
  }
  SECTION("truncated normal stays in bounds, also for far-tail intervals") {
    const double inf = std::numeric_limits<double>::infinity();
    const std::vector<Distribution> ds = {
        Distribution::truncated_normal(50.0, 20.0, 10.0, 60.0),
        Distribution::truncated_normal(0.0, 1.0, 5.0, 6.0),
        Distribution::truncated_normal(0.0, 1.0, -inf, -4.0),
        Distribution::truncated_normal(0.0, 1.0, 3.0, inf),
        Distribution::truncated_normal(2.0, 0.1, 1.0, 2.0000001),
    };
    for (const Distribution& d : ds) {
      INFO(d.describe());
      REQUIRE_NOTHROW(d.validate());
      const auto& p = std::get<Distribution::TruncatedNormal>(d.params());
      for (double u : {0x1.0p-53, 1e-12, 1e-6, 0.1, 0.5, 0.9, 1.0 - 1e-12, 1.0 - 0x1.0p-53}) {
        const double x = d.quantile(u);
        CHECK(x >= p.lo);
        CHECK(x <= p.hi);
        CHECK(std::isfinite(x));
        if (u > 1e-9 && u < 1.0 - 1e-9) CHECK(d.cdf(x) == Approx(u).epsilon(1e-6));
      }
      Stream s(3, 0, 0);
      for (int i = 0; i < 2000; ++i) {
        const double x = d.quantile(s.uniform());
        CHECK((x >= p.lo && x <= p.hi));
      }
    }
  }
  SECTION("quantile and cdf are inverse") {
    for (const Distribution& d :
         {Distribution::uniform(-1.0, 3.0), Distribution::normal(2.0, 0.5),
          Distribution::lognormal(1.5, 0.8), Distribution::truncated_normal(1.0, 1.0, 0.0, 4.0)}) {
      INFO(d.describe());
      for (double u : {0.001, 0.05, 0.3, 0.5, 0.77, 0.999})
        CHECK(d.cdf(d.quantile(u)) == Approx(u).epsilon(1e-12));
      CHECK(d.quantile(0.2) < d.quantile(0.7));
    }
  }
  SECTION("discrete: sorted by value, weighted, zero weights never drawn") {
    const Distribution d = Distribution::discrete({30.0, 10.0, 20.0, 40.0}, {1.0, 2.0, 0.0, 1.0});
    const auto& p = std::get<Distribution::Discrete>(d.params());
    CHECK(p.values == std::vector<double>{10.0, 20.0, 30.0, 40.0});
    CHECK(p.weights == std::vector<double>{2.0, 0.0, 1.0, 1.0});
    CHECK(d.quantile(0.01) == 10.0);
    CHECK(d.quantile(0.49) == 10.0);
    CHECK(d.quantile(0.51) == 30.0);
    CHECK(d.quantile(0.76) == 40.0);
    CHECK(d.cdf(25.0) == 0.5);
    Stream s(5, 0, 0);
    int tens = 0;
    for (int i = 0; i < 4000; ++i) {
      const double x = d.quantile(s.uniform());
      CHECK(x != 20.0);
      tens += x == 10.0;
    }
    CHECK(tens == Approx(2000).margin(150));
  }
}

TEST_CASE("distributions: validate() rejects bad parameters with a clear message", "[study]") {
  const double inf = std::numeric_limits<double>::infinity();
  CHECK_NOTHROW(Distribution::normal(0.0, 1.0).validate());
  CHECK_THROWS_WITH(Distribution::normal(0.0, 0.0).validate(),
                    Contains("sd must be finite and > 0"));
  CHECK_THROWS_WITH(Distribution::normal(0.0, -1.0).validate(), Contains("normal(mean=0, sd=-1)"));
  CHECK_THROWS_WITH(Distribution::uniform(2.0, 2.0).validate(), Contains("lo must be < hi"));
  CHECK_THROWS_WITH(Distribution::uniform(0.0, inf).validate(), Contains("finite"));
  CHECK_THROWS_WITH(Distribution::truncated_normal(0.0, 1.0, 3.0, 1.0).validate(),
                    Contains("lo must be < hi"));
  CHECK_THROWS_WITH(Distribution::truncated_normal(0.0, 1.0, 40.0, 50.0).validate(),
                    Contains("probability"));
  CHECK_THROWS_WITH(Distribution::truncated_normal(0.0, 1.0, 0.0, 1e-12).validate(),
                    Contains("check the bounds"));
  CHECK_THROWS_WITH(Distribution::lognormal(0.0, 0.5).validate(), Contains("median must be"));
  CHECK_THROWS_WITH(Distribution::lognormal(1.0, 0.0).validate(), Contains("sigma must be"));
  CHECK_THROWS_WITH(Distribution::discrete({}).validate(), Contains("at least one value"));
  CHECK_THROWS_WITH(Distribution::discrete({1.0, 2.0}, {1.0, -1.0}).validate(), Contains(">= 0"));
  CHECK_THROWS_WITH(Distribution::discrete({1.0, 2.0}, {0.0, 0.0}).validate(),
                    Contains("positive"));
  CHECK_THROWS_WITH(Distribution::discrete({1.0, 2.0}, {1.0}).validate(),
                    Contains("2 values but 1 weights"));
  CHECK_THROWS_WITH(Distribution::discrete({1.0, std::nan("")}).validate(), Contains("finite"));
  CHECK_THROWS_AS(Distribution::normal(0.0, 1.0).quantile(0.0), std::invalid_argument);
  CHECK_THROWS_AS(Distribution::normal(0.0, 1.0).quantile(1.0), std::invalid_argument);
}

TEST_CASE("Sobol: unscrambled points are the published Joe-Kuo points", "[study]") {
  // Joe and Kuo, new-joe-kuo-6.21201: dimension 1 is van der Corput; dimension 2 has s = 1, a = 0,
  // m = (1); dimension 3 has s = 2, a = 1, m = (1, 3). Gray-code order, point 0 included.
  const SobolSequence sobol(3);
  const std::vector<std::vector<double>> expected = {
      {0, 0.5, 0.75, 0.25, 0.375, 0.875, 0.625, 0.125},
      {0, 0.5, 0.25, 0.75, 0.375, 0.875, 0.125, 0.625},
      {0, 0.5, 0.25, 0.75, 0.625, 0.125, 0.875, 0.375},
  };
  for (std::size_t d = 0; d < 3; ++d)
    for (std::uint64_t i = 0; i < 8; ++i) {
      INFO("dimension " << d + 1 << ", point " << i);
      CHECK(sobol.value(i, d) == expected[d][i]);
    }
  CHECK(sobol.point(5) == std::vector<double>{0.875, 0.875, 0.125});
  CHECK_THROWS_AS(SobolSequence(0), std::invalid_argument);
  CHECK_THROWS_AS(SobolSequence(SobolSequence::max_dimensions() + 1), std::invalid_argument);
  CHECK_THROWS_AS(sobol.value(std::uint64_t{1} << 32, 0), std::out_of_range);
}

TEST_CASE("Sobol: agrees with boost::random::sobol_engine in 64 dimensions", "[study]") {
  // Boost skips point 0, so its k-th vector is point k + 1.
  const std::size_t dims = 64;
  const SobolSequence sobol(dims);
  boost::random::sobol_engine<std::uint32_t, 32> engine(dims);
  bool same = true;
  for (std::uint64_t k = 0; k < 2000; ++k)
    for (std::size_t d = 0; d < dims; ++d) same = same && engine() == sobol.bits(k + 1, d);
  CHECK(same);
}

TEST_CASE("Sobol: plain and Owen-scrambled points are stratified", "[study]") {
  const SobolSequence plain(8);
  const ScrambledSobol scrambled(8, 12345);
  for (unsigned m = 0; m <= 10; ++m) {
    const std::uint64_t n = std::uint64_t{1} << m;
    for (std::size_t d = 0; d < 8; ++d) {
      std::vector<double> a, b;
      for (std::uint64_t i = 0; i < n; ++i) {
        a.push_back(plain.value(i, d));
        b.push_back(scrambled.value(i, d));
      }
      INFO("m = " << m << ", dimension " << d);
      CHECK(one_per_stratum(a));
      CHECK(one_per_stratum(b));
    }
  }
  // Dimensions 0 and 1 form a (0, m, 2)-net: every 2^a x 2^(m-a) box holds one point.
  const unsigned m = 8;
  const std::uint64_t n = std::uint64_t{1} << m;
  for (unsigned a = 0; a <= m; ++a) {
    std::set<std::pair<std::uint64_t, std::uint64_t>> boxes;
    for (std::uint64_t i = 0; i < n; ++i)
      boxes.insert({static_cast<std::uint64_t>(scrambled.value(i, 0) * double(1u << a)),
                    static_cast<std::uint64_t>(scrambled.value(i, 1) * double(1u << (m - a)))});
    CHECK(boxes.size() == n);
  }
}

TEST_CASE("Sobol: scrambled points depend only on (seed, index, dimension)", "[study]") {
  const ScrambledSobol s3(3, 99), s7(7, 99), other(3, 100);
  bool same = true, differs = false, inside = true;
  for (std::uint64_t i = 0; i < 256; ++i)
    for (std::size_t d = 0; d < 3; ++d) {
      const double u = s3.value(i, d);
      same = same && u == s7.value(i, d);
      differs = differs || u != other.value(i, d);
      inside = inside && u > 0.0 && u < 1.0;
    }
  CHECK(same);
  CHECK(differs);
  CHECK(inside);
  CHECK(ScrambledSobol(3, 99).point(17) == s3.point(17));
  // Scrambling moves point 0 away from the origin.
  CHECK(s3.value(0, 0) != 0.0);
}

TEST_CASE("list design zips the levels", "[study]") {
  const std::vector<Factor> f = {{"a", {1, 2, 3}, {}}, {"b", {10, 20, 30}, {}}};
  const CaseTable t = list_design(f);
  CHECK(t.keys == std::vector<std::string>{"a", "b"});
  REQUIRE(t.rows.size() == 3);
  CHECK(t.rows[0] == std::vector<double>{1, 10});
  CHECK(t.rows[2] == std::vector<double>{3, 30});
  CHECK(t.case_id == std::vector<std::uint64_t>{0, 1, 2});
  CHECK(t.role == std::vector<std::string>{"", "", ""});
  CHECK_THROWS_WITH(list_design({{"a", {1, 2, 3}, {}}, {"b", {10, 20}, {}}}),
                    Contains("factor 'b' has 2 levels but factor 'a' has 3"));
  CHECK_THROWS_WITH(list_design({{"a", {1}, {}}, {"a", {2}, {}}}), Contains("appears twice"));
  CHECK_THROWS_WITH(list_design({{"a", {}, {}}}), Contains("no levels"));
}

TEST_CASE("full grid: Cartesian product, last factor fastest", "[study]") {
  const std::vector<Factor> f = {{"a", {1, 2}, {}}, {"b", {10, 20, 30}, {}}, {"c", {-1, -2}, {}}};
  const CaseTable t = full_grid(f);
  REQUIRE(t.rows.size() == 12);
  CHECK(t.rows[0] == std::vector<double>{1, 10, -1});
  CHECK(t.rows[1] == std::vector<double>{1, 10, -2});
  CHECK(t.rows[2] == std::vector<double>{1, 20, -1});
  std::size_t r = 0;
  for (double a : f[0].levels)
    for (double b : f[1].levels)
      for (double c : f[2].levels) CHECK(t.rows[r++] == std::vector<double>{a, b, c});
  CHECK(t.case_id.back() == 11);
}

TEST_CASE("one-at-a-time: base first, then each factor through its other levels", "[study]") {
  const std::vector<Factor> f = {
      {"a", {1, 2, 3}, {}}, {"b", {10, 20}, {}}, {"c", {5, 6, 7, 8}, {}}};
  const CaseTable t = one_at_a_time(f, {2, 10, 8});
  REQUIRE(t.rows.size() == 1 + 2 + 1 + 3);
  const std::vector<std::vector<double>> expected = {{2, 10, 8}, {1, 10, 8}, {3, 10, 8}, {2, 20, 8},
                                                     {2, 10, 5}, {2, 10, 6}, {2, 10, 7}};
  CHECK(t.rows == expected);
  CHECK(t.case_id.size() == 7);
  CHECK_THROWS_WITH(one_at_a_time(f, {1, 2}), Contains("base point has 2 values for 3 factors"));
}

TEST_CASE("sampled designs: sizes, reproducibility, seeds", "[study]") {
  const std::vector<Factor> f = sampled_factors();
  using DesignFn = CaseTable (*)(const std::vector<Factor>&, std::size_t, std::uint64_t);
  const std::vector<std::pair<std::string, DesignFn>> designs = {
      {"monte_carlo", monte_carlo},
      {"latin_hypercube", latin_hypercube},
      {"sobol_design", sobol_design}};
  for (const auto& [name, design] : designs) {
    INFO(name);
    const CaseTable t = design(f, 64, 7);
    CHECK(t.rows.size() == 64);
    CHECK(t.keys.size() == 4);
    for (const auto& row : t.rows) CHECK(row.size() == 4);
    std::vector<std::uint64_t> ids(64);
    std::iota(ids.begin(), ids.end(), std::uint64_t{0});
    CHECK(t.case_id == ids);
    const CaseTable again = design(f, 64, 7);
    CHECK(again.rows == t.rows);
    const CaseTable other = design(f, 64, 8);
    CHECK(other.rows != t.rows);
    for (const auto& row : t.rows) {
      CHECK(row[3] >= 10.0);
      CHECK(row[3] <= 60.0);
    }
    CHECK_THROWS_WITH(design({{"x", {1, 2}, {}}}, 4, 1),
                      Contains("factor 'x' has no distribution"));
    CHECK_THROWS_WITH(design({{"x", {}, Distribution::normal(0, -1)}}, 4, 1),
                      Contains("factor 'x': normal(mean=0, sd=-1): sd must be"));
    CHECK_THROWS_WITH(design(f, 0, 1), Contains("n > 0"));
  }
}

TEST_CASE("Monte Carlo: case k's values do not depend on n or on later factors", "[study]") {
  const std::vector<Factor> f = sampled_factors();
  const CaseTable small = monte_carlo(f, 10, 2024);
  const CaseTable large = monte_carlo(f, 100, 2024);
  for (std::size_t k = 0; k < 10; ++k) CHECK(small.rows[k] == large.rows[k]);
  const CaseTable fewer = monte_carlo({f[0], f[1]}, 10, 2024);
  for (std::size_t k = 0; k < 10; ++k) {
    CHECK(fewer.rows[k][0] == small.rows[k][0]);
    CHECK(fewer.rows[k][1] == small.rows[k][1]);
  }
  // Case k's factor j is the quantile of Stream(seed, k, j).
  CHECK(small.rows[3][2] == f[2].dist->quantile(Stream(2024, 3, 2).uniform()));
}

TEST_CASE("Latin hypercube: each factor hits each of its n strata exactly once", "[study]") {
  const std::vector<Factor> f = sampled_factors();
  for (std::size_t n : {1u, 2u, 7u, 50u, 256u}) {
    const CaseTable t = latin_hypercube(f, n, 11);
    for (std::size_t j = 0; j < f.size(); ++j) {
      std::vector<double> p;
      for (double x : column(t, j)) p.push_back(f[j].dist->cdf(x));
      INFO("n = " << n << ", factor " << f[j].key);
      CHECK(one_per_stratum(p));
    }
  }
  // The strata are shuffled, independently per factor.
  const std::size_t n = 50;
  const CaseTable t = latin_hypercube(f, n, 11);
  std::vector<std::vector<long>> strata(2);
  for (std::size_t j = 0; j < 2; ++j)
    for (double x : column(t, j))
      strata[j].push_back(std::lround(std::floor(f[j].dist->cdf(x) * n)));
  CHECK(strata[0] != strata[1]);
  CHECK_FALSE(std::is_sorted(strata[0].begin(), strata[0].end()));
}

TEST_CASE("Sobol design: scrambled points through the quantiles, stratified", "[study]") {
  const std::vector<Factor> f = sampled_factors();
  const CaseTable t = sobol_design(f, 128, 5);
  const ScrambledSobol sobol(f.size(), 5);
  CHECK(t.rows[9][1] == f[1].dist->quantile(sobol.value(9, 1)));
  for (std::size_t j = 0; j < f.size(); ++j) {
    std::vector<double> p;
    for (double x : column(t, j)) p.push_back(f[j].dist->cdf(x));
    CHECK(one_per_stratum(p));
  }
}

TEST_CASE("Saltelli design: A, B and A_B^(i) blocks", "[study]") {
  const std::vector<Factor> f = sampled_factors();
  const std::size_t n = 32, d = f.size();
  const CaseTable t = saltelli_design(f, n, 3);
  REQUIRE(t.rows.size() == n * (d + 2));
  REQUIRE(t.role.size() == t.rows.size());
  CHECK(t.case_id.back() == n * (d + 2) - 1);
  const ScrambledSobol sobol(2 * d, 3);
  for (std::size_t k = 0; k < n; ++k) {
    const auto& a = t.rows[k];
    const auto& b = t.rows[n + k];
    CHECK(t.role[k] == "A");
    CHECK(t.role[n + k] == "B");
    for (std::size_t j = 0; j < d; ++j) {
      CHECK(a[j] == f[j].dist->quantile(sobol.value(k, j)));
      CHECK(b[j] == f[j].dist->quantile(sobol.value(k, d + j)));
    }
    for (std::size_t i = 0; i < d; ++i) {
      const auto& ab = t.rows[(2 + i) * n + k];
      CHECK(t.role[(2 + i) * n + k] == "AB:" + std::to_string(i));
      for (std::size_t j = 0; j < d; ++j) CHECK(ab[j] == (j == i ? b[j] : a[j]));
    }
  }
  CHECK(saltelli_design(f, n, 3).rows == t.rows);
  CHECK(saltelli_design(f, n, 4).rows != t.rows);
}

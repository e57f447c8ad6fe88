// io::Archive (sim/io/checkpoint.hpp): what is written is read back bit for bit, in order; a
// truncated or corrupt buffer is an error, never a huge allocation.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <deque>
#include <limits>
#include <map>
#include <stdexcept>

#include "sim/io/checkpoint.hpp"
#include "sim/io/files.hpp"

using je::io::Archive;

namespace {
struct Pod {
  std::uint32_t i, j;
};
struct WithMember {
  std::vector<double> v;
  std::string name;
  template <class A>
  void checkpoint(A& a) {
    a(v, name);
  }
};
}  // namespace

TEST_CASE("an archive reads back what it wrote, bit for bit", "[unit]") {
  double d = -0.0, nan = std::numeric_limits<double>::quiet_NaN();
  float f = 1.0f / 3.0f;
  std::uint64_t u = 0xdeadbeefcafef00dull;
  bool b = true;
  std::string s = std::string("with\0nul", 8);
  std::vector<float> vf = {1.5f, -2.25f, 1e-30f};
  std::vector<std::vector<std::uint32_t>> nested = {{1, 2}, {}, {3}};
  std::vector<Pod> pods = {{1, 2}, {3, 4}};
  std::deque<std::pair<double, double>> dq = {{0.1, 0.2}, {0.3, 0.4}};
  std::map<std::string, WithMember> m = {{"a", {{1, 2}, "x"}}, {"b", {{}, "y"}}};
  je::io::CsvTable table({"t_s", "u_m_per_s"});
  table.comment("# a comment");
  table.row({0.5, 1.25});
  std::map<std::string, je::io::CsvTable> tables = {{"series", table}};

  Archive w = Archive::writer();
  w(d, nan, f, u, b, s, vf, nested, pods, dq, m, tables);

  double d2 = 1, nan2 = 0;
  float f2 = 0;
  std::uint64_t u2 = 0;
  bool b2 = false;
  std::string s2;
  std::vector<float> vf2;
  std::vector<std::vector<std::uint32_t>> nested2;
  std::vector<Pod> pods2;
  std::deque<std::pair<double, double>> dq2;
  std::map<std::string, WithMember> m2;
  std::map<std::string, je::io::CsvTable> tables2;
  Archive r = Archive::reader(w.bytes());
  r(d2, nan2, f2, u2, b2, s2, vf2, nested2, pods2, dq2, m2, tables2);
  CHECK(r.remaining() == 0);
  CHECK(std::signbit(d2));
  CHECK(std::isnan(nan2));
  CHECK(std::memcmp(&f, &f2, sizeof f) == 0);
  CHECK(u2 == u);
  CHECK(b2);
  CHECK(s2 == s);
  CHECK(vf2 == vf);
  CHECK(nested2 == nested);
  REQUIRE(pods2.size() == 2);
  CHECK(pods2[1].j == 4);
  CHECK(dq2 == dq);
  REQUIRE(m2.size() == 2);
  CHECK(m2["a"].v == std::vector<double>{1, 2});
  CHECK(m2["b"].name == "y");
  CHECK(tables2.at("series").str() == table.str());
}

TEST_CASE("a truncated or corrupt archive is an error", "[unit]") {
  std::vector<double> v(100, 1.0);
  Archive w = Archive::writer();
  w(v);
  std::vector<double> back;
  Archive half = Archive::reader(w.bytes().substr(0, w.bytes().size() / 2));
  CHECK_THROWS_AS(half(back), std::runtime_error);
  // a length field of 2^60 elements: refused before anything is allocated
  std::string bad = w.bytes();
  const std::uint64_t huge = 1ull << 60;
  std::memcpy(bad.data(), &huge, sizeof huge);
  Archive corrupt = Archive::reader(bad);
  CHECK_THROWS_AS(corrupt(back), std::runtime_error);
}

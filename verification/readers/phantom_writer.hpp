// A writer of Phantom's native dump format, for tests and the fuzz corpus only: synthetic
// dumps of problems Phantom's fixtures do not cover (dustybox, shock tubes, diffusion), laid
// out as Phantom writes them (the section order and tags of the real dumps in
// verification/fixtures/phantom, read by readers/src/phantom.cpp): the magic-number record, the
// file id, eight tagged header sections (default int, int*1, int*2, int*4, int*8, default real,
// real*4, real*8; 8-byte default reals), then two array blocks of which the second (sink
// particles) is empty.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace multigrain::testing {

struct PhantomDump {
  std::vector<std::pair<std::string, int>> ints;       // default-int header (nparttot etc.)
  std::vector<std::pair<std::string, int>> int4s;      // int*4 header (ieos, iexternalforce)
  std::vector<std::pair<std::string, double>> reals;   // default-real header (time, hfact, ...)
  std::vector<std::pair<std::string, double>> real8s;  // real*8 header (udist, umass, utime)
  std::vector<std::int8_t> itype;                      // empty: every particle is gas (type 1)
  /// real*8 particle arrays in file order; a tag may repeat (dustfrac per species).
  std::vector<std::pair<std::string, std::vector<double>>> arrays;
  std::vector<float> h;  // real*4, as Phantom

  /// The standard header of `n` particles by type (1-based types; 28 types as Phantom).
  void set_types(const std::map<int, std::int64_t>& count, const std::map<int, double>& mass,
                 int ndustlarge, int ndustsmall) {
    std::int64_t total = 0;
    for (const auto& [type, c] : count) total += c;
    ints.emplace_back("nparttot", int(total));
    ints.emplace_back("ntypes", 28);
    for (int type = 1; type <= 28; ++type)
      ints.emplace_back("npartoftype", count.contains(type) ? int(count.at(type)) : 0);
    ints.emplace_back("nblocks", 1);
    ints.emplace_back("nptmass", 0);
    ints.emplace_back("ndustlarge", ndustlarge);
    ints.emplace_back("ndustsmall", ndustsmall);
    ints.emplace_back("idust", 7);
    for (int type = 1; type <= 28; ++type)
      reals.emplace_back("massoftype", mass.contains(type) ? mass.at(type) : 0.0);
  }

  [[nodiscard]] std::string bytes() const {
    std::string out;
    const auto record = [&](const std::string& payload) {
      const auto n = std::uint32_t(payload.size());
      out.append(reinterpret_cast<const char*>(&n), 4);
      out += payload;
      out.append(reinterpret_cast<const char*>(&n), 4);
    };
    const auto raw = [](const auto& v) {
      return std::string(reinterpret_cast<const char*>(&v), sizeof v);
    };
    const auto tag = [](const std::string& t) {
      std::string s = t;
      s.resize(16, ' ');
      return s;
    };
    record(raw(std::int32_t(60769)) + raw(double(60878)) + raw(std::int32_t(60878)) +
           raw(std::int32_t(1)) + raw(std::int32_t(690706)));
    std::string id = "FT:Phantom:synthetic (multigrain tests)";
    id.resize(100, ' ');
    record(id);
    const auto section = [&](const auto& entries, auto as_value) {
      record(raw(std::int32_t(entries.size())));
      if (entries.empty()) return;
      std::string tags, values;
      for (const auto& [t, v] : entries) {
        tags += tag(t);
        values += raw(as_value(v));
      }
      record(tags);
      record(values);
    };
    const auto empty = std::vector<std::pair<std::string, int>>{};
    section(ints, [](int v) { return std::int32_t(v); });
    section(empty, [](int v) { return std::int8_t(v); });
    section(empty, [](int v) { return std::int16_t(v); });
    section(int4s, [](int v) { return std::int32_t(v); });
    std::vector<std::pair<std::string, int>> counts;  // the int*8 copies of the counts
    for (const auto& [t, v] : ints)
      if (t == "nparttot" || t == "ntypes" || t == "npartoftype") counts.emplace_back(t, v);
    section(counts, [](int v) { return std::int64_t(v); });
    section(reals, [](double v) { return v; });
    section(std::vector<std::pair<std::string, double>>{}, [](double v) { return float(v); });
    section(real8s, [](double v) { return v; });
    record(raw(std::int32_t(2)));  // two array blocks: particles and (no) sinks
    const std::int64_t n = std::int64_t(h.size());
    std::array<std::int32_t, 8> nums{};
    nums[1] = itype.empty() ? 0 : 1;
    nums[6] = 1;
    nums[7] = std::int32_t(arrays.size());
    std::string head = raw(n);
    for (auto v : nums) head += raw(v);
    record(head);
    record(raw(std::int64_t(0)) + std::string(32, '\0'));
    if (!itype.empty()) {
      record(tag("itype"));
      record(std::string(reinterpret_cast<const char*>(itype.data()), itype.size()));
    }
    record(tag("h"));
    record(std::string(reinterpret_cast<const char*>(h.data()), 4 * h.size()));
    for (const auto& [t, values] : arrays) {
      record(tag(t));
      record(std::string(reinterpret_cast<const char*>(values.data()), 8 * values.size()));
    }
    return out;
  }
};

}  // namespace multigrain::testing

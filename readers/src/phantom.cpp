// Phantom's snapshots: the native dump (Fortran unformatted sequential records with 4-byte
// markers, little-endian; layout of Phantom's dump_utils module, src/main/utils_dumpfiles.f90)
// and phantom2hdf5's HDF5 files, both turned into a Snapshot the same way.
// Over 400 lines: the two containers of one format share its record layout, its header's
// tags and every validation of a count or length against the file, which belong together.
#include <fmt/format.h>
#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "hdf5_support.hpp"
#include "multigrain/readers/readers.hpp"

namespace multigrain::readers {
namespace {

using Arrays = std::map<std::string, std::vector<std::vector<double>>>;
using Header = std::map<std::string, std::vector<double>>;

/// Reads the records of a Fortran sequential file held in memory, checking each marker pair.
class RecordReader {
 public:
  RecordReader(const std::string& bytes, std::string name)
      : bytes_(bytes), name_(std::move(name)) {}

  std::string next(const std::string& what) {
    const std::size_t start = pos_;
    const std::uint32_t length = marker(what);
    if (pos_ + length + 4 > bytes_.size())
      throw std::runtime_error(fmt::format(
          "{}: truncated record ({}) at byte {}: {} bytes announced, {} left", name_, what, start,
          length, bytes_.size() - pos_ - std::min<std::size_t>(bytes_.size() - pos_, 4)));
    std::string payload = bytes_.substr(pos_, length);
    pos_ += length;
    if (marker(what) != length)
      throw std::runtime_error(fmt::format(
          "{}: record ({}) at byte {} has mismatched length markers", name_, what, start));
    return payload;
  }
  [[nodiscard]] bool done() const { return pos_ >= bytes_.size(); }
  [[nodiscard]] const std::string& name() const { return name_; }

 private:
  std::uint32_t marker(const std::string& what) {
    if (pos_ + 4 > bytes_.size())
      throw std::runtime_error(
          fmt::format("{}: file ends inside a record marker ({}) at byte {}", name_, what, pos_));
    std::uint32_t v;
    std::memcpy(&v, bytes_.data() + pos_, 4);
    pos_ += 4;
    return v;
  }
  const std::string& bytes_;
  std::string name_;
  std::size_t pos_ = 0;
};

template <class T>
T read_at(const std::string& s, std::size_t offset) {
  T v;
  std::memcpy(&v, s.data() + offset, sizeof(T));
  return v;
}

/// The value of element i of a payload of type k of the 8-type order (default int, int*1,
/// int*2, int*4, int*8, default real, real*4, real*8).
double value_of(const std::string& payload, int kind, std::size_t i, int real_size) {
  switch (kind) {
    case 0:
    case 3:
      return read_at<std::int32_t>(payload, 4 * i);
    case 1:
      return read_at<std::int8_t>(payload, i);
    case 2:
      return read_at<std::int16_t>(payload, 2 * i);
    case 4:
      return double(read_at<std::int64_t>(payload, 8 * i));
    case 5:
      return real_size == 8 ? read_at<double>(payload, 8 * i) : read_at<float>(payload, 4 * i);
    case 6:
      return read_at<float>(payload, 4 * i);
    default:
      return read_at<double>(payload, 8 * i);
  }
}

std::string trimmed(const std::string& s) {
  const auto end = s.find_last_not_of(' ');
  const auto begin = s.find_first_not_of(' ');
  return end == std::string::npos ? "" : s.substr(begin, end - begin + 1);
}

std::vector<std::string> tags_of(const std::string& payload, std::size_t n, const RecordReader& r) {
  if (payload.size() != 16 * n)
    throw std::runtime_error(
        fmt::format("{}: a tag record of {} bytes for {} tags of 16", r.name(), payload.size(), n));
  std::vector<std::string> tags;
  for (std::size_t i = 0; i < n; ++i) tags.push_back(trimmed(payload.substr(16 * i, 16)));
  return tags;
}

double first(const Header& h, const std::string& tag, const std::string& name) {
  const auto it = h.find(tag);
  if (it == h.end() || it->second.empty())
    throw std::runtime_error(fmt::format("{}: the header has no '{}'", name, tag));
  return it->second.front();
}

/// A header count or index as an int, checked (a corrupt file may hold any real there).
int header_int(const Header& h, const std::string& tag, int fallback, int lo, int hi,
               const std::string& name) {
  if (!h.contains(tag)) return fallback;
  const double v = first(h, tag, name);
  if (!(v >= lo && v <= hi) || v != std::floor(v))
    throw std::runtime_error(
        fmt::format("{}: header '{}' = {} (a whole number in [{}, {}])", name, tag, v, lo, hi));
  return int(v);
}

}  // namespace

/// Phantom's arrays and header as a Snapshot: gas (type 1) as the particles, dust types
/// (idust ... idust + ndustlarge - 1) as two-fluid phases, one-fluid dust fractions from the
/// repeated `dustfrac` arrays; densities from h (the dumps store none).
SnapshotFile phantom_snapshot(Header header, Arrays arrays, const std::string& name,
                              const std::string& format) {
  SnapshotFile f;
  f.format = format;
  for (const char* tag : {"x", "y", "z", "vx", "vy", "vz", "h"})
    if (!arrays.contains(tag))
      throw std::runtime_error(
          fmt::format("{}: no '{}' array (a Phantom full dump has x, y, z, "
                      "vx, vy, vz and h)",
                      name, tag));
  const std::size_t n = arrays["x"][0].size();
  for (const auto& [tag, list] : arrays)
    for (const auto& a : list)
      if (a.size() != n)
        throw std::runtime_error(
            fmt::format("{}: array '{}' has {} values for {} particles", name, tag, a.size(), n));
  const double hfact = first(header, "hfact", name), t = first(header, "time", name);
  const auto& mass = header["massoftype"];
  const int idust = header_int(header, "idust", 7, 1, 1000, name);
  const int nlarge = header_int(header, "ndustlarge", 0, 0, 1000, name);
  const int nsmall = header_int(header, "ndustsmall", 0, 0, 1000, name);
  // Values another code wrote as NaN or infinity are named, not passed on into the errors.
  for (const char* tag : {"x", "y", "z", "vx", "vy", "vz", "h", "u", "dustfrac"}) {
    if (!arrays.contains(tag)) continue;
    for (const auto& a : arrays[tag])
      for (std::size_t i = 0; i < a.size(); ++i)
        if (!std::isfinite(a[i]))
          throw std::runtime_error(
              fmt::format("{}: array '{}' holds a non-finite value ({}) at particle {}", name, tag,
                          a[i], i + 1));
  }
  if (!std::isfinite(hfact) || !(hfact > 0) || !std::isfinite(t) || t < 0)
    throw std::runtime_error(fmt::format(
        "{}: header hfact = {}, time = {} (hfact in (0, inf), time in [0, inf))", name, hfact, t));
  const bool adiabatic = header.contains("ieos") && first(header, "ieos", name) == 2;
  const auto& fractions = arrays["dustfrac"];
  if (nsmall > 0 && int(fractions.size()) < nsmall)
    throw std::runtime_error(fmt::format(
        "{}: the header has {} one-fluid dust species but the file holds {} dustfrac array(s); "
        "a file from the stock phantom2hdf5 keeps only the first of repeated arrays: read the "
        "native dump, or convert it with a converter that writes dustfrac_2 ... dustfrac_{}",
        name, nsmall, fractions.size(), nsmall));
  solver::Snapshot& s = f.snapshot;
  s.dim = 3;
  s.t = t;
  s.dust_phases.resize(std::size_t(nlarge));
  s.eps.resize(std::size_t(nsmall));
  std::size_t dead = 0, other = 0;
  const auto& itype = arrays["itype"];
  // The arrays looked up once, not per particle.
  std::array<const std::vector<double>*, 3> position, velocity;
  for (int d = 0; d < 3; ++d) {
    position[std::size_t(d)] = &arrays[std::string(1, "xyz"[d])][0];
    velocity[std::size_t(d)] = &arrays[std::string("v") + "xyz"[d]][0];
  }
  const std::vector<double>& smoothing = arrays["h"][0];
  const std::vector<double>* energy = adiabatic && arrays.contains("u") ? &arrays["u"][0] : nullptr;
  // Particle a appended to a set (the gas or a dust phase: the same fields).
  const auto append = [&](auto& set, std::size_t a, double m, double h, double rho) {
    for (std::size_t d = 0; d < 3; ++d) {
      set.x[d].push_back((*position[d])[a]);
      set.v[d].push_back((*velocity[d])[a]);
    }
    set.m.push_back(m);
    set.h.push_back(h);
    set.rho.push_back(rho);
  };
  for (std::size_t a = 0; a < n; ++a) {
    const int type = itype.empty() ? 1 : int(itype[0][a]);
    const double h = smoothing[a];
    if (h < 0) {  // Phantom marks dead or inactive particles by a negative h
      ++dead;
      continue;
    }
    if (type < 1 || std::size_t(type) > mass.size()) {
      ++other;
      continue;
    }
    const double m = mass[std::size_t(type - 1)];
    if (!(m > 0) || !std::isfinite(m) || h == 0)
      throw std::runtime_error(
          fmt::format("{}: particle {} of type {} has mass {} and h {} (both must be positive)",
                      name, a + 1, type, m, h));
    const double rho = m * std::pow(hfact / h, 3);
    // The checks our own files pass (readers.cpp): a density that overflows or underflows, a
    // negative energy or a dust fraction outside [0, 1] is the file's error, not a result.
    if (!std::isfinite(rho) || !(rho > 0))
      throw std::runtime_error(fmt::format(
          "{}: particle {}: density m (hfact/h)^3 = {} from m = {}, h = {} is not in (0, inf)",
          name, a + 1, rho, m, h));
    if (type == 1 && energy && !((*energy)[a] >= 0))
      throw std::runtime_error(fmt::format("{}: array 'u', particle {}: {} is not in [0, inf)",
                                           name, a + 1, (*energy)[a]));
    if (type == 1)
      for (int j = 0; j < nsmall; ++j)
        if (const double e = fractions[std::size_t(j)][a]; !(e >= 0 && e <= 1))
          throw std::runtime_error(fmt::format(
              "{}: array 'dustfrac' {}, particle {}: {} is not in [0, 1]", name, j + 1, a + 1, e));
    if (type == 1) {
      append(s, a, m, h, rho);
      if (energy) s.u.push_back((*energy)[a]);
      for (int j = 0; j < nsmall; ++j)
        s.eps[std::size_t(j)].push_back(fractions[std::size_t(j)][a]);
    } else if (type >= idust && type < idust + nlarge) {
      append(s.dust_phases[std::size_t(type - idust)], a, m, h, rho);
    } else {
      ++other;
    }
  }
  f.counts["gas (type 1)"] = s.size();
  for (int j = 0; j < nlarge; ++j)
    f.counts[fmt::format("dust (type {})", idust + j)] = s.dust_phases[std::size_t(j)].size();
  f.notes.push_back(fmt::format(
      "density from h: rho = m (hfact/h)^3 with hfact = {} from the header (the file stores no "
      "density), as splash does",
      hfact));
  if (nsmall > 0)
    f.notes.push_back(fmt::format("{} one-fluid dust fractions from the dustfrac arrays", nsmall));
  if (dead > 0) f.notes.push_back(fmt::format("{} particles with h < 0 (dead) skipped", dead));
  if (other > 0) f.notes.push_back(fmt::format("{} particles of other types skipped", other));
  if (header.contains("xmin")) {
    for (int d = 0; d < 3; ++d) {
      f.lo[std::size_t(d)] = first(header, std::string(1, "xyz"[d]) + "min", name);
      f.hi[std::size_t(d)] = first(header, std::string(1, "xyz"[d]) + "max", name);
    }
    f.box_known = true;
  }
  f.header = std::move(header);
  return f;
}

SnapshotFile read_phantom_native_bytes(const std::string& bytes, const std::string& name) {
  // A Phantom dump opens with a 20- or 24-byte record (below): anything else is another file.
  if (bytes.size() >= 4) {
    const auto first_length = read_at<std::uint32_t>(bytes, 0);
    if (first_length != 20 && first_length != 24)
      throw std::runtime_error(fmt::format(
          "{}: not a Phantom dump (its first record marker announces {} bytes, not 20 or 24)", name,
          first_length));
  }
  RecordReader r(bytes, name);
  // Record 1: int1 = 60769, r1 = real(int2), int2 = 60878, iversion, int1o = 690706; its
  // length tells the size of the default real.
  const std::string first_record = r.next("magic numbers");
  if (first_record.size() != 24 && first_record.size() != 20)
    throw std::runtime_error(fmt::format("{}: not a Phantom dump (first record of {} bytes)", name,
                                         first_record.size()));
  const int real_size = first_record.size() == 24 ? 8 : 4;
  if (read_at<std::int32_t>(first_record, 0) != 60769 ||
      read_at<std::int32_t>(first_record, 4 + real_size) != 60878)
    throw std::runtime_error(fmt::format(
        "{}: not a little-endian Phantom dump (magic numbers 60769/60878 not found)", name));
  const std::string id = r.next("file id");
  if (id.size() < 2 || id[1] != 'T')
    throw std::runtime_error(
        fmt::format("{}: an untagged Phantom dump (file id '{}'), which "
                    "this reader does not read",
                    name, trimmed(id.substr(0, 40))));
  const int sizes[8] = {4, 1, 2, 4, 8, real_size, 4, 8};
  Header header;
  std::set<std::string> earlier;  // tags of the sections already read
  for (int k = 0; k < 8; ++k) {
    const std::string count = r.next("header count");
    if (count.size() != 4)
      throw std::runtime_error(
          fmt::format("{}: a header count record of {} bytes", name, count.size()));
    const auto n = read_at<std::int32_t>(count, 0);
    if (n < 0 || n > 100000)
      throw std::runtime_error(fmt::format("{}: a header section of {} tags", name, n));
    if (n == 0) continue;
    const auto tags = tags_of(r.next("header tags"), std::size_t(n), r);
    const std::string values = r.next("header values");
    if (values.size() != std::size_t(n) * std::size_t(sizes[k]))
      throw std::runtime_error(fmt::format("{}: header values of {} bytes for {} tags of {} bytes",
                                           name, values.size(), n, sizes[k]));
    for (std::size_t i = 0; i < std::size_t(n); ++i) {
      // A tag repeated in a section is an array; the same tag in a later section (the int*8
      // copies of the counts) is kept apart, as phantom2hdf5 does (suffix _i8).
      const std::string tag =
          earlier.contains(tags[i]) ? tags[i] + (k == 4 ? "_i8" : fmt::format("_{}", k)) : tags[i];
      header[tag].push_back(value_of(values, k, i, real_size));
    }
    for (const auto& tag : tags) earlier.insert(tag);
  }
  const std::string block_count = r.next("array block count");
  const auto nblockarrays = read_at<std::int32_t>(block_count, 0);
  const int nblocks = header_int(header, "nblocks", 1, 1, 1000000, name);
  // Each array-block header is a 48-byte record, so a count the rest of the file cannot hold
  // is corrupt (found by fuzzing: a count of 2^31 asked for 15 GB).
  if (nblocks < 1 || nblockarrays < 1 || nblockarrays % nblocks != 0 ||
      std::size_t(nblockarrays) > bytes.size() / 48)
    throw std::runtime_error(
        fmt::format("{}: {} array blocks for {} MPI blocks", name, nblockarrays, nblocks));
  const int lengths = nblockarrays / nblocks;
  Arrays arrays;
  for (int block = 0; block < nblocks; ++block) {
    const auto count_of_lengths = static_cast<std::size_t>(lengths);
    std::vector<std::int64_t> number(count_of_lengths);
    std::vector<std::array<std::int32_t, 8>> nums(count_of_lengths);
    for (int j = 0; j < lengths; ++j) {
      const std::string head = r.next("array block header");
      if (head.size() != 40)
        throw std::runtime_error(
            fmt::format("{}: an array block header of {} bytes (40 expected)", name, head.size()));
      number[std::size_t(j)] = read_at<std::int64_t>(head, 0);
      if (number[std::size_t(j)] < 0 || std::uint64_t(number[std::size_t(j)]) > bytes.size())
        throw std::runtime_error(
            fmt::format("{}: an array block of {} particles in a file of {} bytes", name,
                        number[std::size_t(j)], bytes.size()));
      for (int k = 0; k < 8; ++k)
        nums[std::size_t(j)][std::size_t(k)] = read_at<std::int32_t>(head, 8 + 4 * k);
    }
    for (int j = 0; j < lengths; ++j)
      for (int k = 0; k < 8; ++k)
        for (int i = 0; i < nums[std::size_t(j)][std::size_t(k)]; ++i) {
          const auto tag = tags_of(r.next("array tag"), 1, r)[0];
          const std::string data = r.next("array '" + tag + "'");
          const auto count = std::size_t(number[std::size_t(j)]);
          if (data.size() != count * std::size_t(sizes[k]))
            throw std::runtime_error(fmt::format("{}: array '{}' of {} bytes for {} values of {}",
                                                 name, tag, data.size(), count, sizes[k]));
          if (j != 0) continue;  // the particles only (block 2 holds sink particles)
          std::vector<double> values(count);
          for (std::size_t a = 0; a < count; ++a) values[a] = value_of(data, k, a, real_size);
          arrays[tag].push_back(std::move(values));
        }
  }
  return phantom_snapshot(std::move(header), std::move(arrays), name, "phantom");
}

SnapshotFile read_phantom_native(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open", path.string()));
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return read_phantom_native_bytes(bytes.str(), path.string());
}

namespace {
SnapshotFile read_phantom_hdf5_here(const std::filesystem::path& path);
}  // namespace

SnapshotFile read_phantom_hdf5(const std::filesystem::path& path) {
  detail::refuse_if_libhdf5_crashes(path, [&] { read_phantom_hdf5_here(path); });
  return read_phantom_hdf5_here(path);
}

namespace {

/// read_phantom_hdf5 in this process.
SnapshotFile read_phantom_hdf5_here(const std::filesystem::path& path) {
  const std::string name = path.string();
  detail::H5File file(path);
  Header header;
  for (const auto& tag : file.members("header")) header[tag] = file.read("header/" + tag);
  // Repeated arrays as a patched converter writes them: dustfrac, dustfrac_2, ... (HDF5 lists
  // names alphabetically, so dustfrac_10 before dustfrac_2: put each tag's repeats in order).
  std::vector<std::tuple<std::string, int, std::string>> tags;  // base, repeat, dataset
  for (const auto& tag : file.members("particles")) {
    std::string base = tag;
    int repeat = 1;
    const auto underscore = tag.rfind('_');
    if (underscore != std::string::npos && underscore + 1 < tag.size() &&
        tag.find_first_not_of("0123456789", underscore + 1) == std::string::npos) {
      base = tag.substr(0, underscore);
      repeat = std::stoi(tag.substr(underscore + 1));
    }
    tags.emplace_back(base, repeat, tag);
  }
  std::sort(tags.begin(), tags.end());
  Arrays arrays;
  for (const auto& [base, repeat, tag] : tags) {
    const auto dims = file.shape("particles/" + tag);
    std::vector<double> values = file.read("particles/" + tag);
    // phantom2hdf5 merges vectors into one (npart, 3) dataset named tag-minus-x + "xyz".
    if (base.size() >= 3 && base.ends_with("xyz") && dims.size() == 2 && dims[1] == 3) {
      const std::string stem = base.substr(0, base.size() - 3);
      for (int d = 0; d < 3; ++d) {
        std::vector<double> component(dims[0]);
        for (std::size_t a = 0; a < dims[0]; ++a) component[a] = values[3 * a + std::size_t(d)];
        arrays[stem + "xyz"[d]].push_back(std::move(component));
      }
      continue;
    }
    arrays[base].push_back(std::move(values));
  }
  return phantom_snapshot(std::move(header), std::move(arrays), name, "phantom-h5");
}

}  // namespace

}  // namespace multigrain::readers

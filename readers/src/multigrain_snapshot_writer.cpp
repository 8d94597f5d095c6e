// Writing our own HDF5 snapshot format (read by read_multigrain_hdf5, readers.cpp): datasets
// with units and descriptions, the run's scene, parameters and code in root attributes.
#include <hdf5.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <vector>

#include "hdf5_support.hpp"
#include "multigrain/common/atomic_file.hpp"
#include "multigrain/readers/multigrain_snapshot.hpp"

namespace multigrain::readers {
namespace {

using detail::Handle;

void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5: failed to write " + what);
}

void string_attribute(hid_t obj, const std::string& name, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  check(H5Tset_size(type.get(), value.empty() ? 1 : value.size()), name);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "scalar space");
  Handle attr(H5Acreate2(obj, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose, "attribute " + name);
  check(H5Awrite(attr.get(), type.get(), value.empty() ? "" : value.c_str()), name);
}

template <class T>
void number_attribute(hid_t obj, const std::string& name, T value, hid_t type) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "scalar space");
  Handle attr(H5Acreate2(obj, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
              "attribute " + name);
  check(H5Awrite(attr.get(), type, &value), name);
}

void dataset(hid_t file, const std::string& name, const std::vector<double>& data,
             const std::string& units, const std::string& description) {
  const hsize_t dims[1] = {data.size()};
  Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose, "dataspace " + name);
  Handle set(H5Dcreate2(file, name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT,
                        H5P_DEFAULT),
             H5Dclose, "dataset " + name);
  if (!data.empty())
    check(H5Dwrite(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), name);
  string_attribute(set.get(), "units", units);
  string_attribute(set.get(), "description", description);
}

/// Writes `bytes` to `path` with every error checked (a full disk, a file size limit).
void write_bytes(const std::filesystem::path& path, const std::vector<unsigned char>& bytes) {
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> out(std::fopen(path.c_str(), "wb"),
                                                            std::fclose);
  if (!out) throw std::runtime_error("cannot open " + path.string() + ": " + std::strerror(errno));
  if (std::fwrite(bytes.data(), 1, bytes.size(), out.get()) != bytes.size() ||
      std::fflush(out.get()) != 0)
    throw std::runtime_error("failed writing " + path.string() + ": " + std::strerror(errno));
}

}  // namespace

void write_multigrain_hdf5(const std::filesystem::path& path, const solver::Snapshot& s,
                           const SnapshotMetadata& meta) {
  // Our messages say what failed; HDF5's own diagnostic stack stays off the user's terminal.
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  // The file is built in memory (HDF5's core driver, no backing store) and written to disk by
  // us: a failed write (disk full) is then an ordinary error, and libhdf5 is never left
  // holding a file it could not close (which crashed at exit).
  std::vector<unsigned char> image;
  {
    Handle access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "file access list");
    check(H5Pset_fapl_core(access.get(), std::size_t(1) << 20, 0), "core driver");
    Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.get()), H5Fclose,
                "file " + path.string() + " in memory");
    const hid_t root = file.get();
    number_attribute(root, "time", s.t, H5T_NATIVE_DOUBLE);
    number_attribute(root, "step", s.step, H5T_NATIVE_LONG);
    number_attribute(root, "dimensions", s.dim, H5T_NATIVE_INT);
    number_attribute(root, "particles", static_cast<long>(s.size()), H5T_NATIVE_LONG);
    string_attribute(root, "scene", meta.scene);
    string_attribute(root, "code", "multigrain " + meta.code_version);
    string_attribute(root, "units", meta.units);
    if (!meta.outputs_json.empty()) string_attribute(root, "outputs", meta.outputs_json);
    {
      Handle params(H5Gcreate2(root, "parameters", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                    "group parameters");
      for (const auto& [k, v] : meta.params) string_attribute(params.get(), k, v);
    }
    const char* axes[3] = {"x", "y", "z"};
    for (int d = 0; d < s.dim; ++d) {
      dataset(root, axes[d], s.x[d], "length", std::string("position, ") + axes[d]);
      dataset(root, std::string("v") + axes[d], s.v[d], "length/time",
              std::string("velocity, ") + axes[d]);
    }
    dataset(root, "m", s.m, "mass", "particle mass");
    dataset(root, "h", s.h, "length", "smoothing length");
    dataset(root, "rho", s.rho, "mass/length^dim", "density (SPH sum)");
    if (!s.u.empty()) dataset(root, "u", s.u, "length^2/time^2", "specific thermal energy");
    for (std::size_t j = 0; j < s.eps.size(); ++j)
      dataset(
          root, "eps" + std::to_string(j + 1), s.eps[j], "1",
          "dust fraction rho_d,j/rho of species " + std::to_string(j + 1) + " (one-fluid dust)");
    // Two-fluid dust phases, each in its own group with the same datasets.
    for (std::size_t j = 0; j < s.dust_phases.size(); ++j) {
      const auto& ph = s.dust_phases[j];
      const std::string group = "dust" + std::to_string(j + 1);
      Handle g(H5Gcreate2(root, group.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
               "group " + group);
      for (int d = 0; d < s.dim; ++d) {
        dataset(g.get(), axes[d], ph.x[d], "length", std::string("dust position, ") + axes[d]);
        dataset(g.get(), std::string("v") + axes[d], ph.v[d], "length/time",
                std::string("dust velocity, ") + axes[d]);
      }
      dataset(g.get(), "m", ph.m, "mass", "dust particle mass");
      dataset(g.get(), "h", ph.h, "length", "dust smoothing length");
      dataset(g.get(), "rho", ph.rho, "mass/length^dim", "dust density (SPH sum over the phase)");
    }
    if (!s.restart.empty() || !s.restart_numbers.empty()) {
      Handle g(H5Gcreate2(root, "restart", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
               "group restart");
      for (const auto& [name, values] : s.restart)
        dataset(g.get(), name, values, "", "restart data (multigrain run --restart)");
      for (const auto& [name, value] : s.restart_numbers)
        number_attribute(g.get(), name, value, H5T_NATIVE_DOUBLE);
    }
    check(H5Fflush(root, H5F_SCOPE_GLOBAL), "flush");
    const ssize_t size = H5Fget_file_image(root, nullptr, 0);
    if (size <= 0) throw std::runtime_error("HDF5: no file image of " + path.string());
    image.resize(std::size_t(size));
    if (H5Fget_file_image(root, image.data(), image.size()) != size)
      throw std::runtime_error("HDF5: incomplete file image of " + path.string());
  }
  write_atomically(path, [&](const std::filesystem::path& tmp) { write_bytes(tmp, image); });
}

}  // namespace multigrain::readers

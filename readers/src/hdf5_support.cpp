// Read-only HDF5 access for the snapshot readers (see hdf5_support.hpp).
#include "hdf5_support.hpp"

#include <fmt/format.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace multigrain::readers::detail {
namespace {

struct Closer {
  hid_t id;
  herr_t (*close)(hid_t);
  ~Closer() {
    if (id >= 0) close(id);
  }
};

herr_t collect(hid_t, const char* name, const H5L_info_t*, void* out) {
  static_cast<std::vector<std::string>*>(out)->push_back(name);
  return 0;
}

herr_t collect_attribute(hid_t, const char* name, const H5A_info_t*, void* out) {
  static_cast<std::vector<std::string>*>(out)->push_back(name);
  return 0;
}

}  // namespace

H5File::H5File(const std::filesystem::path& path) : name_(path.string()) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  if (!is_hdf5(path)) throw std::runtime_error(fmt::format("{}: not an HDF5 file", name_));
  id_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id_ < 0) throw std::runtime_error(fmt::format("{}: cannot open as HDF5", name_));
}

H5File::~H5File() {
  if (id_ >= 0) H5Fclose(id_);
}

void H5File::fail(const std::string& what) const {
  throw std::runtime_error(fmt::format("{}: {}", name_, what));
}

bool H5File::has(const std::string& object) const {
  // Each link on the path must exist before the next is asked about.
  std::string partial;
  for (std::size_t start = 0; start <= object.size();) {
    const std::size_t slash = object.find('/', start);
    partial = object.substr(0, slash);
    if (H5Lexists(id_, partial.c_str(), H5P_DEFAULT) <= 0) return false;
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  return true;
}

std::vector<std::string> H5File::members(const std::string& group) const {
  if (!has(group)) fail(fmt::format("no group '{}'", group));
  Closer g{H5Gopen2(id_, group.c_str(), H5P_DEFAULT), H5Gclose};
  if (g.id < 0) fail(fmt::format("'{}' is not a group", group));
  std::vector<std::string> names;
  H5Literate(g.id, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect, &names);
  return names;
}

std::vector<std::size_t> H5File::shape(const std::string& dataset) const {
  if (!has(dataset)) fail(fmt::format("no dataset '{}'", dataset));
  Closer d{H5Dopen2(id_, dataset.c_str(), H5P_DEFAULT), H5Dclose};
  if (d.id < 0) fail(fmt::format("'{}' is not a dataset", dataset));
  Closer space{H5Dget_space(d.id), H5Sclose};
  const int rank = H5Sget_simple_extent_ndims(space.id);
  if (rank < 0 || rank > 8) fail(fmt::format("dataset '{}' has rank {}", dataset, rank));
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.id, dims.data(), nullptr);
  return {dims.begin(), dims.end()};
}

std::vector<double> H5File::read(const std::string& dataset) const {
  std::size_t count = 1;
  for (std::size_t n : shape(dataset)) count *= n;
  Closer d{H5Dopen2(id_, dataset.c_str(), H5P_DEFAULT), H5Dclose};
  Closer type{H5Dget_type(d.id), H5Tclose};
  const H5T_class_t cls = H5Tget_class(type.id);
  if (cls != H5T_INTEGER && cls != H5T_FLOAT)
    fail(fmt::format("dataset '{}' is not numeric", dataset));
  std::vector<double> values(count);
  if (count > 0 &&
      H5Dread(d.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
    fail(fmt::format("cannot read dataset '{}'", dataset));
  return values;
}

std::vector<std::string> H5File::attribute_names(const std::string& object) const {
  Closer o{H5Oopen(id_, object.c_str(), H5P_DEFAULT), H5Oclose};
  if (o.id < 0) fail(fmt::format("no object '{}'", object));
  std::vector<std::string> names;
  hsize_t index = 0;
  H5Aiterate2(o.id, H5_INDEX_NAME, H5_ITER_INC, &index, collect_attribute, &names);
  return names;
}

bool H5File::has_attribute(const std::string& object, const std::string& name) const {
  return H5Aexists_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

std::string H5File::string_attribute(const std::string& object, const std::string& name) const {
  Closer a{H5Aopen_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  if (a.id < 0) fail(fmt::format("no attribute '{}' on '{}'", name, object));
  Closer type{H5Aget_type(a.id), H5Tclose};
  if (H5Tget_class(type.id) != H5T_STRING) fail(fmt::format("attribute '{}' is not text", name));
  if (H5Tis_variable_str(type.id) > 0) {
    char* text = nullptr;
    Closer memtype{H5Tcopy(H5T_C_S1), H5Tclose};
    H5Tset_size(memtype.id, H5T_VARIABLE);
    if (H5Aread(a.id, memtype.id, &text) < 0) fail(fmt::format("cannot read attribute '{}'", name));
    std::string out = text ? text : "";
    H5free_memory(text);
    return out;
  }
  const std::size_t size = H5Tget_size(type.id);
  std::string out(size, '\0');
  if (H5Aread(a.id, type.id, out.data()) < 0) fail(fmt::format("cannot read attribute '{}'", name));
  out.resize(out.find('\0') == std::string::npos ? out.size() : out.find('\0'));
  return out;
}

double H5File::number_attribute(const std::string& object, const std::string& name) const {
  Closer a{H5Aopen_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  if (a.id < 0) fail(fmt::format("no attribute '{}' on '{}'", name, object));
  double value = 0;
  if (H5Aread(a.id, H5T_NATIVE_DOUBLE, &value) < 0)
    fail(fmt::format("cannot read attribute '{}'", name));
  return value;
}

bool is_hdf5(const std::filesystem::path& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  return H5Fis_hdf5(path.c_str()) > 0;
}

void refuse_if_libhdf5_crashes(const std::filesystem::path& path,
                               const std::function<void()>& read) {
  const pid_t child = ::fork();
  if (child < 0)
    throw std::runtime_error(fmt::format("{}: cannot check the file in a child process: {}",
                                         path.string(), std::strerror(errno)));
  if (child == 0) {
    // The child's verdict is its exit: it writes nothing and flushes nothing of the parent's. A
    // fault ends it by its signal, whatever handler the parent had (a sanitizer's, a fuzzer's).
    for (const int fault : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) ::signal(fault, SIG_DFL);
    int status = 0;
    try {
      read();
    } catch (...) {
      status = 3;
    }
    ::_exit(status);
  }
  int status = 0;
  while (::waitpid(child, &status, 0) < 0)
    if (errno != EINTR)
      throw std::runtime_error(fmt::format("{}: lost the child process checking it: {}",
                                           path.string(), std::strerror(errno)));
  if (WIFSIGNALED(status))
    throw std::runtime_error(fmt::format(
        "{}: corrupt HDF5 file: libhdf5 crashed reading it (signal {}, {}); the file cannot be "
        "read",
        path.string(), WTERMSIG(status), ::strsignal(WTERMSIG(status))));
  // 0: it read; 3: it threw (the read here gives the message). Anything else ended it early.
  if (!WIFEXITED(status) || (WEXITSTATUS(status) != 0 && WEXITSTATUS(status) != 3))
    throw std::runtime_error(fmt::format(
        "{}: corrupt HDF5 file: reading it ended its child process with status {}; the file "
        "cannot be read",
        path.string(), WIFEXITED(status) ? WEXITSTATUS(status) : -1));
}

}  // namespace multigrain::readers::detail

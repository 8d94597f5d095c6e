// Internal to the readers: HDF5 ids behind RAII handles, a read-only HDF5 file, with HDF5's own
// error stack kept off the terminal (our messages name the file and the dataset).
#pragma once

#include <hdf5.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace multigrain::readers::detail {

/// An HDF5 object id closed by its own close function when it goes out of scope; an invalid id
/// (< 0) is an error naming `what`.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle(hid_t id, Closer close, const std::string& what) : id_(id), close_(close) {
    if (id_ < 0) throw std::runtime_error("HDF5: cannot create " + what);
  }
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  [[nodiscard]] hid_t get() const { return id_; }

 private:
  hid_t id_;
  Closer close_;
};

class H5File {
 public:
  explicit H5File(const std::filesystem::path& path);
  ~H5File();
  H5File(const H5File&) = delete;
  H5File& operator=(const H5File&) = delete;

  [[nodiscard]] bool has(const std::string& object) const;
  /// The names in a group, in HDF5's (alphabetical) order.
  [[nodiscard]] std::vector<std::string> members(const std::string& group) const;
  [[nodiscard]] std::vector<std::size_t> shape(const std::string& dataset) const;
  /// Every value of a numeric dataset, converted to double (row-major).
  [[nodiscard]] std::vector<double> read(const std::string& dataset) const;
  [[nodiscard]] std::vector<std::string> attribute_names(const std::string& object) const;
  [[nodiscard]] bool has_attribute(const std::string& object, const std::string& name) const;
  [[nodiscard]] std::string string_attribute(const std::string& object,
                                             const std::string& name) const;
  [[nodiscard]] double number_attribute(const std::string& object, const std::string& name) const;

 private:
  [[noreturn]] void fail(const std::string& what) const;
  hid_t id_ = -1;
  std::string name_;
};

/// Whether the file starts with the HDF5 signature.
bool is_hdf5(const std::filesystem::path& path);

/// Runs `read` once in a child process first: libhdf5 (1.10) itself crashes on some corrupted
/// files (a bit flipped in an attribute message segfaults inside H5Aiterate2), which no check
/// of ours before the call can rule out. A child that dies by a signal is reported as a
/// runtime_error naming the file; otherwise (read or threw) the caller reads for real.
void refuse_if_libhdf5_crashes(const std::filesystem::path& path,
                               const std::function<void()>& read);

}  // namespace multigrain::readers::detail

#pragma once
// A small RAII wrapper over the HDF5 C API: datasets of doubles or int64 with a shape,
// groups created on demand from slash-separated paths, scalar attributes, and
// resizable (chunked) 2-D datasets that grow by rows for time series flushed as a run goes.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace flexmem::io {

class H5File {
 public:
  static H5File create(const std::string& path);     // truncates; writers use write_h5_atomically instead
  // A new file kept in memory under `name` (nothing is written to disk); image() returns its bytes.
  static H5File create_in_memory(const std::string& name);
  static H5File open_read(const std::string& path);  // throws flexmem::Error if missing/invalid
  static H5File open_append(const std::string& path);
  ~H5File();
  H5File(H5File&& other) noexcept;
  H5File& operator=(H5File&& other) noexcept;
  H5File(const H5File&) = delete;
  H5File& operator=(const H5File&) = delete;

  // shape empty means {data.size()}; the product of shape must equal data.size().
  void write(const std::string& path, const std::vector<double>& data, std::vector<std::uint64_t> shape = {});
  void write(const std::string& path, const std::vector<std::int64_t>& data, std::vector<std::uint64_t> shape = {});
  void write_string(const std::string& path, const std::string& text);  // scalar string dataset

  // Growable 2-D table of doubles with `columns` columns; append_rows adds rows and flushes.
  void create_table(const std::string& path, std::uint64_t columns);
  void append_rows(const std::string& path, const std::vector<double>& rows);

  // `object` is a group or dataset path ("/" for the root); created as a group if absent.
  void write_attribute(const std::string& object, const std::string& name, double value);
  void write_attribute(const std::string& object, const std::string& name, std::int64_t value);
  void write_attribute(const std::string& object, const std::string& name, const std::string& value);

  bool exists(const std::string& path) const;
  std::vector<std::uint64_t> shape(const std::string& path) const;
  std::vector<double> read_doubles(const std::string& path) const;
  std::vector<std::int64_t> read_int64(const std::string& path) const;
  std::string read_string(const std::string& path) const;
  double read_attribute_double(const std::string& object, const std::string& name) const;
  std::int64_t read_attribute_int64(const std::string& object, const std::string& name) const;
  std::string read_attribute_string(const std::string& object, const std::string& name) const;

  void flush();  // throws flexmem::Error if the data cannot be written out
  std::string image();  // the whole file as it would lie on disk (flushed first)
  // Writes everything out and closes; throws flexmem::Error if that fails. A writer must call it:
  // the destructor closes too, but cannot report a failure.
  void close();
  const std::string& path() const { return path_; }

 private:
  H5File(long long id, std::string path) : id_(id), path_(std::move(path)) {}
  long long id_ = -1;  // hid_t, kept opaque so this header needs no HDF5 include
  std::string path_;
};

// A whole HDF5 file written atomically (io/atomic_file.hpp): `fill` writes into a new file built in
// memory (named as the temporary), whose bytes then go to the temporary with every write checked.
void write_h5_atomically(const std::filesystem::path& target, const std::function<void(H5File&)>& fill);

}  // namespace flexmem::io

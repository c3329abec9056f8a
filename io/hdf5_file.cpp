#include "io/hdf5_file.hpp"

#include <hdf5.h>

#include <numeric>

#include "core/error.hpp"
#include "io/atomic_file.hpp"

namespace flexmem::io {
namespace {

// Closes an HDF5 handle at scope exit.
struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  ~Handle() {
    if (id >= 0) close(id);
  }
};

void quiet_hdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw Error("HDF5 file '" + file + "': " + what);
}

// The innermost cause on HDF5's error stack; for a failed read or write the driver's
// "error message = '<strerror>'" (e.g. 'File too large').
std::string hdf5_cause() {
  std::string cause;
  const auto visit = [](unsigned, const H5E_error2_t* e, void* out) -> herr_t {
    std::string& text = *static_cast<std::string*>(out);
    const std::string desc = e->desc ? e->desc : "";
    const std::size_t at = desc.find("error message = '");
    if (at != std::string::npos) {
      text = desc.substr(at + 17, desc.find('\'', at + 17) - at - 17);
      return 1;  // the system error: stop here
    }
    if (text.empty()) text = desc;
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, visit, &cause);
  return cause.empty() ? "unknown HDF5 error" : cause;
}

// A failed HDF5 call that may have touched the disk: say why.
[[noreturn]] void fail_io(const std::string& file, const std::string& what) { fail(file, what + ": " + hdf5_cause()); }

hid_t open_existing(const std::string& path, unsigned flags, const std::string& purpose) {
  quiet_hdf5();
  if (H5Fis_hdf5(path.c_str()) <= 0) fail(path, "missing or not an HDF5 file");
  const hid_t id = H5Fopen(path.c_str(), flags, H5P_DEFAULT);
  if (id < 0) fail(path, "cannot open for " + purpose);
  return id;
}

hid_t link_properties() {
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  return lcpl;
}

std::uint64_t product(const std::vector<std::uint64_t>& shape) {
  return std::accumulate(shape.begin(), shape.end(), std::uint64_t{1}, std::multiplies<>());
}

template <typename T>
void write_dataset(hid_t file, const std::string& file_name, const std::string& path, const std::vector<T>& data,
                   std::vector<std::uint64_t> shape, hid_t type) {
  if (shape.empty()) shape = {data.size()};
  if (product(shape) != data.size()) fail(file_name, "dataset '" + path + "': shape does not match data size");
  if (H5Lexists(file, path.c_str(), H5P_DEFAULT) > 0) H5Ldelete(file, path.c_str(), H5P_DEFAULT);
  std::vector<hsize_t> dims(shape.begin(), shape.end());
  Handle space{H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose};
  Handle lcpl{link_properties(), H5Pclose};
  Handle set{H5Dcreate2(file, path.c_str(), type, space.id, lcpl.id, H5P_DEFAULT, H5P_DEFAULT), H5Dclose};
  if (set.id < 0) fail(file_name, "cannot create dataset '" + path + "'");
  if (!data.empty() && H5Dwrite(set.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
    fail_io(file_name, "cannot write dataset '" + path + "'");
}

template <typename T>
std::vector<T> read_dataset(hid_t file, const std::string& file_name, const std::string& path, hid_t type) {
  Handle set{H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose};
  if (set.id < 0) fail(file_name, "no dataset '" + path + "'");
  Handle space{H5Dget_space(set.id), H5Sclose};
  const hssize_t count = H5Sget_simple_extent_npoints(space.id);
  std::vector<T> data(static_cast<std::size_t>(count));
  if (count > 0 && H5Dread(set.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
    fail(file_name, "cannot read dataset '" + path + "'");
  return data;
}

hid_t open_or_create_object(hid_t file, const std::string& file_name, const std::string& object) {
  if (object == "/" || object.empty()) return H5Oopen(file, "/", H5P_DEFAULT);
  if (H5Lexists(file, object.c_str(), H5P_DEFAULT) <= 0) {
    Handle lcpl{link_properties(), H5Pclose};
    const hid_t group = H5Gcreate2(file, object.c_str(), lcpl.id, H5P_DEFAULT, H5P_DEFAULT);
    if (group < 0) fail(file_name, "cannot create group '" + object + "'");
    H5Gclose(group);
  }
  const hid_t id = H5Oopen(file, object.c_str(), H5P_DEFAULT);
  if (id < 0) fail(file_name, "cannot open '" + object + "'");
  return id;
}

void write_attribute_raw(hid_t file, const std::string& file_name, const std::string& object,
                         const std::string& name, hid_t type, const void* value) {
  Handle target{open_or_create_object(file, file_name, object), H5Oclose};
  if (H5Aexists(target.id, name.c_str()) > 0) H5Adelete(target.id, name.c_str());
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  Handle attribute{H5Acreate2(target.id, name.c_str(), type, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  if (attribute.id < 0 || H5Awrite(attribute.id, type, value) < 0)
    fail(file_name, "cannot write attribute '" + name + "' of '" + object + "'");
}

hid_t open_attribute(hid_t file, const std::string& file_name, const std::string& object, const std::string& name) {
  Handle target{H5Oopen(file, object.empty() ? "/" : object.c_str(), H5P_DEFAULT), H5Oclose};
  if (target.id < 0) fail(file_name, "no object '" + object + "'");
  const hid_t attribute = H5Aopen(target.id, name.c_str(), H5P_DEFAULT);
  if (attribute < 0) fail(file_name, "no attribute '" + name + "' on '" + object + "'");
  return attribute;
}

std::string read_string_from(hid_t object, bool is_attribute, const std::string& file_name, const std::string& what) {
  Handle type{is_attribute ? H5Aget_type(object) : H5Dget_type(object), H5Tclose};
  if (H5Tget_class(type.id) != H5T_STRING) fail(file_name, what + " is not a string");
  if (H5Tis_variable_str(type.id) > 0) {
    char* text = nullptr;
    Handle memtype{H5Tcopy(H5T_C_S1), H5Tclose};
    H5Tset_size(memtype.id, H5T_VARIABLE);
    const herr_t status = is_attribute ? H5Aread(object, memtype.id, &text)
                                       : H5Dread(object, memtype.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, &text);
    if (status < 0) fail(file_name, "cannot read " + what);
    std::string result = text ? text : "";
    H5free_memory(text);
    return result;
  }
  const std::size_t size = H5Tget_size(type.id);
  std::string result(size, '\0');
  const herr_t status = is_attribute ? H5Aread(object, type.id, result.data())
                                     : H5Dread(object, type.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, result.data());
  if (status < 0) fail(file_name, "cannot read " + what);
  result.resize(result.find('\0') == std::string::npos ? size : result.find('\0'));
  return result;
}

hid_t string_type(std::size_t size) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, size == 0 ? 1 : size);
  H5Tset_strpad(type, H5T_STR_NULLTERM);
  return type;
}

}  // namespace

H5File H5File::create(const std::string& path) {
  quiet_hdf5();
  const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (id < 0) fail(path, "cannot create (folder missing or not writable?)");
  return H5File(id, path);
}

H5File H5File::create_in_memory(const std::string& name) {
  quiet_hdf5();
  Handle access{H5Pcreate(H5P_FILE_ACCESS), H5Pclose};
  if (access.id < 0 || H5Pset_fapl_core(access.id, 1 << 20, 0) < 0) fail(name, "cannot set up an in-memory file");
  const hid_t id = H5Fcreate(name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.id);
  if (id < 0) fail_io(name, "cannot create in memory");
  return H5File(id, name);
}

H5File H5File::open_read(const std::string& path) { return H5File(open_existing(path, H5F_ACC_RDONLY, "reading"), path); }

H5File H5File::open_append(const std::string& path) { return H5File(open_existing(path, H5F_ACC_RDWR, "writing"), path); }

void H5File::close() {
  if (id_ < 0) return;
  const hid_t id = id_;
  id_ = -1;
  // Flush first: H5Fclose defers closing (and so its errors) while any object is still open.
  if (H5Fflush(id, H5F_SCOPE_GLOBAL) < 0) {
    const std::string cause = hdf5_cause();
    H5Fclose(id);
    fail(path_, "cannot write the file out: " + cause);
  }
  if (H5Fclose(id) < 0) fail_io(path_, "cannot close");
}

H5File::~H5File() {
  if (id_ >= 0) H5Fclose(id_);  // fallback only: writers call close() to learn of a failure
}

H5File::H5File(H5File&& other) noexcept : id_(other.id_), path_(std::move(other.path_)) { other.id_ = -1; }

H5File& H5File::operator=(H5File&& other) noexcept {
  if (this != &other) {
    if (id_ >= 0) H5Fclose(id_);
    id_ = other.id_;
    path_ = std::move(other.path_);
    other.id_ = -1;
  }
  return *this;
}

void H5File::write(const std::string& path, const std::vector<double>& data, std::vector<std::uint64_t> shape) {
  write_dataset(id_, path_, path, data, std::move(shape), H5T_NATIVE_DOUBLE);
}

void H5File::write(const std::string& path, const std::vector<std::int64_t>& data, std::vector<std::uint64_t> shape) {
  write_dataset(id_, path_, path, data, std::move(shape), H5T_NATIVE_INT64);
}

void H5File::write_string(const std::string& path, const std::string& text) {
  if (H5Lexists(id_, path.c_str(), H5P_DEFAULT) > 0) H5Ldelete(id_, path.c_str(), H5P_DEFAULT);
  Handle type{string_type(text.size()), H5Tclose};
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  Handle lcpl{link_properties(), H5Pclose};
  Handle set{H5Dcreate2(id_, path.c_str(), type.id, space.id, lcpl.id, H5P_DEFAULT, H5P_DEFAULT), H5Dclose};
  if (set.id < 0) fail(path_, "cannot create dataset '" + path + "'");
  std::string padded = text;
  if (padded.empty()) padded.push_back('\0');
  if (H5Dwrite(set.id, type.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, padded.data()) < 0)
    fail_io(path_, "cannot write dataset '" + path + "'");
}

void H5File::create_table(const std::string& path, std::uint64_t columns) {
  if (H5Lexists(id_, path.c_str(), H5P_DEFAULT) > 0) H5Ldelete(id_, path.c_str(), H5P_DEFAULT);
  hsize_t dims[2] = {0, columns};
  hsize_t max_dims[2] = {H5S_UNLIMITED, columns};
  hsize_t chunk[2] = {64, columns};
  Handle space{H5Screate_simple(2, dims, max_dims), H5Sclose};
  Handle dcpl{H5Pcreate(H5P_DATASET_CREATE), H5Pclose};
  H5Pset_chunk(dcpl.id, 2, chunk);
  Handle lcpl{link_properties(), H5Pclose};
  Handle set{H5Dcreate2(id_, path.c_str(), H5T_NATIVE_DOUBLE, space.id, lcpl.id, dcpl.id, H5P_DEFAULT), H5Dclose};
  if (set.id < 0) fail(path_, "cannot create table '" + path + "'");
}

void H5File::append_rows(const std::string& path, const std::vector<double>& rows) {
  Handle set{H5Dopen2(id_, path.c_str(), H5P_DEFAULT), H5Dclose};
  if (set.id < 0) fail(path_, "no table '" + path + "'");
  Handle space{H5Dget_space(set.id), H5Sclose};
  hsize_t dims[2];
  if (H5Sget_simple_extent_ndims(space.id) != 2) fail(path_, "'" + path + "' is not a 2-D table");
  H5Sget_simple_extent_dims(space.id, dims, nullptr);
  if (dims[1] == 0 || rows.size() % dims[1] != 0) fail(path_, "row length does not match table '" + path + "'");
  const hsize_t added = rows.size() / dims[1];
  if (added == 0) return;
  hsize_t new_dims[2] = {dims[0] + added, dims[1]};
  if (H5Dset_extent(set.id, new_dims) < 0) fail(path_, "cannot extend table '" + path + "'");
  Handle file_space{H5Dget_space(set.id), H5Sclose};
  hsize_t start[2] = {dims[0], 0};
  hsize_t count[2] = {added, dims[1]};
  H5Sselect_hyperslab(file_space.id, H5S_SELECT_SET, start, nullptr, count, nullptr);
  Handle memory_space{H5Screate_simple(2, count, nullptr), H5Sclose};
  if (H5Dwrite(set.id, H5T_NATIVE_DOUBLE, memory_space.id, file_space.id, H5P_DEFAULT, rows.data()) < 0)
    fail_io(path_, "cannot append to table '" + path + "'");
  flush();
}

void H5File::write_attribute(const std::string& object, const std::string& name, double value) {
  write_attribute_raw(id_, path_, object, name, H5T_NATIVE_DOUBLE, &value);
}

void H5File::write_attribute(const std::string& object, const std::string& name, std::int64_t value) {
  write_attribute_raw(id_, path_, object, name, H5T_NATIVE_INT64, &value);
}

void H5File::write_attribute(const std::string& object, const std::string& name, const std::string& value) {
  Handle type{string_type(value.size()), H5Tclose};
  std::string padded = value;
  if (padded.empty()) padded.push_back('\0');
  write_attribute_raw(id_, path_, object, name, type.id, padded.data());
}

bool H5File::exists(const std::string& path) const {
  if (path == "/") return true;
  // Check each prefix: H5Lexists fails on a path whose parent group is missing.
  std::size_t pos = 0;
  while ((pos = path.find('/', pos + 1)) != std::string::npos) {
    if (H5Lexists(id_, path.substr(0, pos).c_str(), H5P_DEFAULT) <= 0) return false;
  }
  return H5Lexists(id_, path.c_str(), H5P_DEFAULT) > 0;
}

std::vector<std::uint64_t> H5File::shape(const std::string& path) const {
  Handle set{H5Dopen2(id_, path.c_str(), H5P_DEFAULT), H5Dclose};
  if (set.id < 0) fail(path_, "no dataset '" + path + "'");
  Handle space{H5Dget_space(set.id), H5Sclose};
  const int rank = H5Sget_simple_extent_ndims(space.id);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank > 0 ? rank : 0));
  if (rank > 0) H5Sget_simple_extent_dims(space.id, dims.data(), nullptr);
  return {dims.begin(), dims.end()};
}

std::vector<double> H5File::read_doubles(const std::string& path) const {
  return read_dataset<double>(id_, path_, path, H5T_NATIVE_DOUBLE);
}

std::vector<std::int64_t> H5File::read_int64(const std::string& path) const {
  return read_dataset<std::int64_t>(id_, path_, path, H5T_NATIVE_INT64);
}

std::string H5File::read_string(const std::string& path) const {
  Handle set{H5Dopen2(id_, path.c_str(), H5P_DEFAULT), H5Dclose};
  if (set.id < 0) fail(path_, "no dataset '" + path + "'");
  return read_string_from(set.id, false, path_, "dataset '" + path + "'");
}

double H5File::read_attribute_double(const std::string& object, const std::string& name) const {
  Handle attribute{open_attribute(id_, path_, object, name), H5Aclose};
  double value = 0.0;
  if (H5Aread(attribute.id, H5T_NATIVE_DOUBLE, &value) < 0) fail(path_, "cannot read attribute '" + name + "'");
  return value;
}

std::int64_t H5File::read_attribute_int64(const std::string& object, const std::string& name) const {
  Handle attribute{open_attribute(id_, path_, object, name), H5Aclose};
  std::int64_t value = 0;
  if (H5Aread(attribute.id, H5T_NATIVE_INT64, &value) < 0) fail(path_, "cannot read attribute '" + name + "'");
  return value;
}

std::string H5File::read_attribute_string(const std::string& object, const std::string& name) const {
  Handle attribute{open_attribute(id_, path_, object, name), H5Aclose};
  return read_string_from(attribute.id, true, path_, "attribute '" + name + "'");
}

void H5File::flush() {
  if (H5Fflush(id_, H5F_SCOPE_GLOBAL) < 0) fail_io(path_, "cannot flush");
}

std::string H5File::image() {
  flush();
  const ssize_t size = H5Fget_file_image(id_, nullptr, 0);
  if (size < 0) fail_io(path_, "cannot take the file image");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  if (H5Fget_file_image(id_, bytes.data(), bytes.size()) != size) fail_io(path_, "cannot take the file image");
  return bytes;
}

void write_h5_atomically(const std::filesystem::path& target, const std::function<void(H5File&)>& fill) {
  // Built in memory, written by write_all: HDF5 1.10 does not survive a failed disk write of its own
  // (its cache is left inconsistent and it crashes closing the file at exit).
  write_atomically(target, [&](const TemporaryFile& temporary) {
    H5File file = H5File::create_in_memory(temporary.path.string());
    fill(file);
    const std::string bytes = file.image();
    file.close();
    write_all(temporary.fd, bytes);
  });
}

}  // namespace flexmem::io

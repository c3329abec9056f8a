// HDF5 wrapper: what is written is read back exactly; tables grow by rows.
#include <catch2/catch.hpp>

#include <filesystem>
#include <random>

#include "io/hdf5_file.hpp"
#include "core/error.hpp"

using flexmem::io::H5File;
namespace fs = std::filesystem;

namespace {
fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() / (name + std::to_string(std::random_device{}()));
}
}  // namespace

TEST_CASE("hdf5 file: datasets, strings, attributes round trip", "[coupling][hdf5]") {
  const fs::path file = scratch("flexmem-h5-") += ".h5";
  {
    H5File f = H5File::create(file.string());
    f.write("a/b/values", std::vector<double>{1.5, -2.25, 3e-300, 4, 5, 6}, {2, 3});
    f.write("ids", std::vector<std::int64_t>{7, -8, 9});
    f.write_string("case/text", "key = 1\n");
    f.write_attribute("a", "scale", 2.5);
    f.write_attribute("/", "steps", std::int64_t{123456789012});
    f.write_attribute("a/b/values", "unit", std::string("m"));
    f.create_table("history", 2);
    f.append_rows("history", {1, 2});
    f.append_rows("history", {3, 4, 5, 6});
  }
  const H5File f = H5File::open_read(file.string());
  CHECK(f.read_doubles("a/b/values") == std::vector<double>{1.5, -2.25, 3e-300, 4, 5, 6});
  CHECK(f.shape("a/b/values") == std::vector<std::uint64_t>{2, 3});
  CHECK(f.read_int64("ids") == std::vector<std::int64_t>{7, -8, 9});
  CHECK(f.read_string("case/text") == "key = 1\n");
  CHECK(f.read_attribute_double("a", "scale") == 2.5);
  CHECK(f.read_attribute_int64("/", "steps") == 123456789012);
  CHECK(f.read_attribute_string("a/b/values", "unit") == "m");
  CHECK(f.shape("history") == std::vector<std::uint64_t>{3, 2});
  CHECK(f.read_doubles("history") == std::vector<double>{1, 2, 3, 4, 5, 6});
  CHECK(f.exists("a/b/values"));
  CHECK(!f.exists("a/c/values"));
  CHECK_THROWS_AS(f.read_doubles("nothing"), flexmem::Error);
  fs::remove(file);
}

TEST_CASE("hdf5 file: clear errors for missing files and shape mismatch", "[coupling][hdf5]") {
  CHECK_THROWS_WITH(H5File::open_read("/nonexistent/x.h5"), Catch::Contains("/nonexistent/x.h5"));
  const fs::path file = scratch("flexmem-h5-") += ".h5";
  H5File f = H5File::create(file.string());
  CHECK_THROWS_WITH(f.write("x", std::vector<double>{1, 2, 3}, {2, 2}), Catch::Contains("shape"));
  fs::remove(file);
}

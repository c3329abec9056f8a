#pragma once
// HDF5 read/write of the complete DEM state (dem/checkpoint.hpp) under one group.
// Values are stored as binary doubles / int64, so a restart is bitwise identical.
#include <filesystem>
#include <string>

#include "io/hdf5_file.hpp"
#include "dem/state.hpp"

namespace flexmem::io {

// Writes every field of `state` below `group` (e.g. "dem") of an open file.
void write_dem_state(H5File& file, const std::string& group, const dem::DemState& state);
// Reads what write_dem_state wrote; throws flexmem::Error naming a missing or malformed dataset.
dem::DemState read_dem_state(const H5File& file, const std::string& group);

// A file holding only the DEM state, written atomically (io/atomic_file.hpp): whole or absent.
void write_dem_checkpoint(const std::filesystem::path& path, const dem::DemState& state);
dem::DemState read_dem_checkpoint(const std::filesystem::path& path);

}  // namespace flexmem::io

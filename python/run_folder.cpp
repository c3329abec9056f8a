// flexmem.read_run: a triaxial run folder (ball, FEM or rigid boundary; finished, stopped or killed)
// read back as numpy arrays: the history from triaxial.h5 (io/hdf5_file.hpp), else from the
// checkpoint's record, else from history.csv; snapshots from the HDF5 file. The column names come
// from the file itself, so runs written with other columns read too.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "io/hdf5_file.hpp"
#include "python/bindings.hpp"
#include "triaxial/checkpoint.hpp"
#include "triaxial/output.hpp"

namespace flexmem::python {

namespace {

namespace fs = std::filesystem;

struct RunSnapshot {
  double axial_strain = 0.0, time = 0.0;
  std::int64_t step = 0;
  py::dict arrays;  // "particle_position" -> (n, 3) ...
};

struct RunFolder {
  fs::path dir;
  std::string source;  // the file the history came from
  std::string name, case_toml, notes;
  double membrane_ball_radius = 0.0;
  std::vector<std::string> columns;
  py::array_t<double> table;  // (rows, columns)
  py::array_t<std::int64_t> membrane_triangles;
  py::array_t<double> membrane_reference;  // (nodes, 3) as installed, where the run wrote it
  std::vector<RunSnapshot> snapshots;
};

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string item; std::getline(in, item, sep);) out.push_back(item);
  return out;
}

template <class T>
py::array_t<T> array(const std::vector<T>& data, std::vector<std::uint64_t> shape) {
  if (shape.empty()) shape = {data.size()};
  std::vector<py::ssize_t> dims(shape.begin(), shape.end());
  py::array_t<T> a(dims);
  if (!data.empty()) std::copy(data.begin(), data.end(), a.mutable_data());
  return a;
}

// (n, 3) for a dataset written with that shape; an absent dataset gives an empty (0, width) array.
py::array_t<double> doubles(const io::H5File& f, const std::string& path, std::uint64_t width) {
  if (!f.exists(path)) return array(std::vector<double>{}, width ? std::vector<std::uint64_t>{0, width} : std::vector<std::uint64_t>{0});
  return array(f.read_doubles(path), f.shape(path));
}
py::array_t<std::int64_t> ints(const io::H5File& f, const std::string& path, std::uint64_t width) {
  if (!f.exists(path)) return array(std::vector<std::int64_t>{}, width ? std::vector<std::uint64_t>{0, width} : std::vector<std::uint64_t>{0});
  return array(f.read_int64(path), f.shape(path));
}

void read_record(const io::H5File& f, const std::string& g, RunFolder& run) {
  const std::string root = g.empty() ? "/" : g;
  run.name = f.read_attribute_string(root, "name");
  run.membrane_ball_radius = f.read_attribute_double(root, "membrane_ball_radius");
  run.case_toml = f.read_string(g + "/case");
  run.notes = f.read_string(g + "/notes");
  run.columns = split(f.read_attribute_string(g + "/history/table", "columns"), ',');
  std::vector<std::uint64_t> shape = f.shape(g + "/history/table");
  if (shape.size() != 2) shape = {0, run.columns.size()};
  run.table = array(f.read_doubles(g + "/history/table"), shape);
  run.membrane_triangles = ints(f, g + "/membrane/triangles", 3);
  run.membrane_reference = doubles(f, g + "/membrane/reference", 3);
  const std::int64_t count = f.read_attribute_int64(g + "/snapshots", "count");
  for (std::int64_t k = 0; k < count; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "%04lld", static_cast<long long>(k));
    const std::string sg = g + "/snapshots/" + name;
    RunSnapshot s;
    s.axial_strain = f.read_attribute_double(sg, "axial_strain");
    s.time = f.read_attribute_double(sg, "time");
    s.step = f.read_attribute_int64(sg, "step");
    s.arrays["particle_position"] = doubles(f, sg + "/particles/position", 3);
    s.arrays["particle_velocity"] = doubles(f, sg + "/particles/velocity", 3);
    s.arrays["particle_radius"] = doubles(f, sg + "/particles/radius", 0);
    s.arrays["contact_pairs"] = ints(f, sg + "/contacts/pairs", 2);
    s.arrays["contact_normal_force"] = doubles(f, sg + "/contacts/normal_force", 0);
    s.arrays["membrane_position"] = doubles(f, sg + "/membrane/position", 3);
    s.arrays["pdf_edges"] = doubles(f, sg + "/pdf/bin_edges", 0);
    s.arrays["pdf_density"] = doubles(f, sg + "/pdf/density", 0);
    s.arrays["profile_z"] = doubles(f, sg + "/profile/z", 0);
    s.arrays["profile_radius"] = doubles(f, sg + "/profile/radius", 0);
    // Fields (empty where the run or its version wrote none): per particle, per membrane node, per triangle.
    s.arrays["particle_displacement_shear"] = doubles(f, sg + "/particles/displacement_shear", 3);
    s.arrays["particle_contact_count"] = ints(f, sg + "/particles/contact_count", 0);
    s.arrays["particle_mean_stress"] = doubles(f, sg + "/particles/mean_stress", 0);
    s.arrays["membrane_displacement_install"] = doubles(f, sg + "/membrane/displacement_install", 3);
    s.arrays["membrane_displacement_shear"] = doubles(f, sg + "/membrane/displacement_shear", 3);
    s.arrays["membrane_contact_pressure"] = doubles(f, sg + "/membrane/contact_pressure", 0);
    s.arrays["membrane_contact_force"] = doubles(f, sg + "/membrane/contact_force", 3);
    for (const char* name : {"strain_major", "strain_minor", "strain_hoop", "strain_axial", "tension_major", "tension_minor",
                             "tension_hoop", "tension_axial"})
      s.arrays[py::str(std::string("membrane_") + name)] = doubles(f, sg + "/membrane/" + name, 0);
    run.snapshots.push_back(std::move(s));
  }
}

// history.csv: a header of column names, then one row per line with the stage by name.
void read_history_csv(const fs::path& path, RunFolder& run) {
  std::ifstream in(path);
  if (!in) throw Error("cannot read " + path.string());
  std::string line;
  if (!std::getline(in, line)) throw Error(path.string() + " is empty (no header)");
  run.columns = split(line, ',');
  std::vector<double> values;
  std::size_t rows = 0;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const std::vector<std::string> fields = split(line, ',');
    if (fields.size() != run.columns.size()) {
      if (in.peek() == EOF) break;  // a last row cut short by a kill
      throw Error(path.string() + ":" + std::to_string(number) + ": " + std::to_string(fields.size()) + " fields, the header has " +
                  std::to_string(run.columns.size()));
    }
    for (std::size_t k = 0; k < fields.size(); ++k) {
      double v = 0.0;
      if (k == 0 && run.columns[0] == "stage") {
        v = -1.0;
        for (int s = 0; s <= 6; ++s)
          if (fields[0] == triaxial::stage_name(static_cast<triaxial::TriaxialStage>(s))) v = s;
      } else {
        char* end = nullptr;
        v = std::strtod(fields[k].c_str(), &end);
        if (end == fields[k].c_str()) {
          throw Error(path.string() + ":" + std::to_string(number) + ": column " + run.columns[k] + " = '" + fields[k] + "' is not a number");
        }
      }
      values.push_back(v);
    }
    ++rows;
  }
  run.table = array(values, {rows, run.columns.size()});
  run.membrane_triangles = array(std::vector<std::int64_t>{}, {0, 3});
  run.membrane_reference = array(std::vector<double>{}, {0, 3});
}

RunFolder read_run(const fs::path& dir) {
  RunFolder run;
  run.dir = dir;
  if (!fs::is_directory(dir)) throw py::value_error("read_run: '" + dir.string() + "' is not a folder");
  try {
    if (fs::exists(dir / "triaxial.h5")) {
      run.source = (dir / "triaxial.h5").string();
      read_record(io::H5File::open_read(run.source), "", run);
    } else if (fs::exists(dir / triaxial::checkpoint_file_name)) {
      run.source = (dir / triaxial::checkpoint_file_name).string();
      read_record(io::H5File::open_read(run.source), "/record", run);
    } else if (fs::exists(dir / "history.csv")) {
      run.source = (dir / "history.csv").string();
      read_history_csv(run.source, run);
    } else {
      throw py::value_error("read_run: '" + dir.string() + "' holds no triaxial.h5, checkpoint.h5 or history.csv");
    }
  } catch (const Error& e) {
    throw py::value_error("read_run: " + std::string(e.what()));
  }
  return run;
}

// The history as {column: 1-D array}, optionally only the rows whose stage is in `stages`.
py::dict history(const RunFolder& run, const std::vector<int>& stages) {
  const auto t = run.table.unchecked<2>();
  std::vector<py::ssize_t> keep;
  for (py::ssize_t i = 0; i < t.shape(0); ++i) {
    bool wanted = stages.empty();
    for (int s : stages) wanted = wanted || static_cast<int>(t(i, 0)) == s;
    if (wanted) keep.push_back(i);
  }
  py::dict out;
  for (std::size_t k = 0; k < run.columns.size(); ++k) {
    py::array_t<double> column(static_cast<py::ssize_t>(keep.size()));
    double* data = column.mutable_data();
    for (std::size_t i = 0; i < keep.size(); ++i) data[i] = t(keep[i], static_cast<py::ssize_t>(k));
    out[py::str(run.columns[k])] = column;
  }
  return out;
}

}  // namespace

void bind_run_folder(py::module_& m) {
  py::class_<RunSnapshot>(m, "Snapshot",
                          "One snapshot of a triaxial run; arrays in SI units, vectors (n, 3), membrane strains and tensions\n"
                          "per triangle (README.md, fields); an array the run did not write is empty.")
      .def_readonly("axial_strain", &RunSnapshot::axial_strain)
      .def_readonly("time", &RunSnapshot::time)
      .def_readonly("step", &RunSnapshot::step)
      .def_readonly("arrays", &RunSnapshot::arrays, "every array below by name")
      .def("__getattr__", [](const RunSnapshot& s, const std::string& name) -> py::object {
        if (s.arrays.contains(name)) return s.arrays[py::str(name)];
        throw py::attribute_error("Snapshot has no '" + name + "'; arrays: " + std::string(py::str(py::list(s.arrays.attr("keys")()))));
      })
      .def("__repr__", [](const RunSnapshot& s) {
        return "<flexmem.Snapshot axial strain " + std::to_string(s.axial_strain) + ", step " + std::to_string(s.step) + ">";
      });
  py::class_<RunFolder>(m, "RunFolder", "A triaxial run folder read by read_run.")
      .def_readonly("dir", &RunFolder::dir)
      .def_readonly("source", &RunFolder::source, "the file the history came from")
      .def_readonly("name", &RunFolder::name)
      .def_readonly("case_toml", &RunFolder::case_toml, "the resolved case the run used")
      .def_property_readonly("notes", [](const RunFolder& r) { return split(r.notes, '\n'); })
      .def_readonly("membrane_ball_radius", &RunFolder::membrane_ball_radius, "m")
      .def_readonly("columns", &RunFolder::columns, "history column names (with units)")
      .def_readonly("table", &RunFolder::table, "the history as a (rows, columns) array")
      .def_property_readonly("history", [](const RunFolder& r) { return history(r, {}); }, "{column: array}, every row")
      .def_property_readonly("shear", [](const RunFolder& r) {
        return history(r, {static_cast<int>(triaxial::TriaxialStage::shear), static_cast<int>(triaxial::TriaxialStage::done)});
      }, "{column: array}, the shearing rows only")
      .def_readonly("membrane_triangles", &RunFolder::membrane_triangles, "(m, 3) indices into Snapshot.membrane_position")
      .def_readonly("membrane_reference", &RunFolder::membrane_reference, "(nodes, 3) membrane as installed (empty: none written)")
      .def_readonly("snapshots", &RunFolder::snapshots)
      .def("__repr__", [](const RunFolder& r) {
        return "<flexmem.RunFolder " + r.dir.string() + ": " + std::to_string(r.table.shape(0)) + " history rows, " +
               std::to_string(r.snapshots.size()) + " snapshots>";
      });
  m.def("read_run", &read_run, py::arg("dir"),
        "Reads a triaxial run folder: history from triaxial.h5, else checkpoint.h5, else history.csv; snapshots from the HDF5.");
  py::dict stages;
  for (int s = 0; s <= 6; ++s) stages[py::int_(s)] = triaxial::stage_name(static_cast<triaxial::TriaxialStage>(s));
  m.attr("stages") = stages;
}

}  // namespace flexmem::python

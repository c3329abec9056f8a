// flexmem.Case: a triaxial case (file or built-in default) whose keys are read and set from
// Python, checked like the case file: unknown key -> KeyError, wrong type -> TypeError, value out
// of range or inconsistent -> ValueError, each naming the key and the value. A Case is always valid.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <set>
#include <variant>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "python/bindings.hpp"
#include "python/case_keys.hpp"
#include "triaxial/case.hpp"

namespace flexmem::python {

namespace {

using triaxial::Parameter;
using triaxial::TriaxialCase;
using triaxial::ValueRef;

std::string shown(py::handle value) {
  return std::string(py::str(py::type::handle_of(value).attr("__name__"))) + " " + std::string(py::repr(value));
}

bool is_number(py::handle v) { return !PyBool_Check(v.ptr()) && (PyFloat_Check(v.ptr()) || PyIndex_Check(v.ptr())); }
bool is_integer(py::handle v) { return !PyBool_Check(v.ptr()) && PyIndex_Check(v.ptr()); }

std::string doc_of(const Parameter& p) { return p.doc.empty() ? "" : " (" + p.doc + ")"; }

[[noreturn]] void type_error(const Parameter& p, const char* expected, py::handle value) {
  throw py::type_error(p.key + " must be " + expected + ", got " + shown(value) + doc_of(p));
}

}  // namespace

const Parameter& find_case_key(const std::string& key) {
  for (const Parameter& p : triaxial::triaxial_parameters())
    if (p.key == key) return p;
  const std::string section = key.substr(0, key.find('.'));
  std::string known;
  for (const Parameter& p : triaxial::triaxial_parameters())
    if (p.key.compare(0, section.size() + 1, section + ".") == 0) known += (known.empty() ? "" : ", ") + p.key;
  if (known.empty()) {
    std::set<std::string> sections;
    for (const Parameter& p : triaxial::triaxial_parameters()) sections.insert(p.key.substr(0, p.key.find('.')));
    for (const auto& s : sections) known += (known.empty() ? "" : ", ") + s + ".*";
  }
  throw py::key_error("unknown case key '" + key + "'; known keys: " + known);
}

py::object case_value(const TriaxialCase& c, const Parameter& p) {
  TriaxialCase scratch = c;  // the table hands out mutable references
  const ValueRef ref = p.ref(scratch);
  return std::visit([](auto* v) { return py::cast(*v); }, ref);
}

void assign_case_value(TriaxialCase& c, const Parameter& p, py::handle value) {
  const ValueRef ref = p.ref(c);
  if (auto* d = std::get_if<double*>(&ref)) {
    if (!is_number(value)) type_error(p, "a number", value);
    **d = value.cast<double>();
  } else if (auto* i = std::get_if<std::int64_t*>(&ref)) {
    if (!is_integer(value)) type_error(p, "an integer", value);
    **i = value.cast<std::int64_t>();
  } else if (auto* b = std::get_if<bool*>(&ref)) {
    if (!PyBool_Check(value.ptr())) type_error(p, "True or False", value);
    **b = value.cast<bool>();
  } else if (auto* s = std::get_if<std::string*>(&ref)) {
    if (!PyUnicode_Check(value.ptr())) type_error(p, "a string", value);
    **s = value.cast<std::string>();
  } else if (auto* list = std::get_if<std::vector<double>*>(&ref)) {
    if (PyUnicode_Check(value.ptr()) || !py::isinstance<py::iterable>(value)) type_error(p, "a list of numbers", value);
    std::vector<double> numbers;
    for (py::handle e : value) {
      if (!is_number(e)) type_error(p, "a list of numbers", value);
      numbers.push_back(e.cast<double>());
    }
    **list = std::move(numbers);
  }
  c.lines.erase(p.key);  // the value no longer comes from the file's line
}

void set_case_values(TriaxialCase& c, const std::vector<std::pair<std::string, py::handle>>& values) {
  TriaxialCase candidate = c;
  for (const auto& [key, value] : values) assign_case_value(candidate, find_case_key(key), value);
  // Checked without the file's name: a message must not point at a line the value did not come from.
  TriaxialCase unsourced = candidate;
  unsourced.source.clear();
  try {
    triaxial::validate(unsourced);
  } catch (const Error& e) {
    throw py::value_error(e.what());
  }
  c = std::move(candidate);
}

namespace {

TriaxialCase load(const std::optional<std::filesystem::path>& path, bool quick, const std::optional<py::dict>& overrides) {
  TriaxialCase c;
  try {
    c = path ? triaxial::read_triaxial_case(*path) : triaxial::default_triaxial_case();
  } catch (const Error& e) {
    throw py::value_error(e.what());
  }
  if (quick) c = triaxial::quick_variant(c);
  if (overrides) {
    std::vector<std::pair<std::string, py::handle>> values;
    for (auto [key, value] : *overrides) {
      if (!PyUnicode_Check(key.ptr())) throw py::type_error("case keys are strings like 'test.boundary', got " + shown(key));
      values.emplace_back(key.cast<std::string>(), value);
    }
    set_case_values(c, values);
  }
  return c;
}

py::list key_table() {
  py::list out;
  for (const Parameter& p : triaxial::triaxial_parameters()) {
    py::dict d;
    d["key"] = p.key;
    d["unit"] = p.unit;
    d["doc"] = p.doc;
    TriaxialCase defaults;  // every key's default (case.hpp), as cases/README.md lists them
    const ValueRef ref = p.ref(defaults);
    d["default"] = std::visit([](auto* v) { return py::cast(*v); }, ref);
    if (std::holds_alternative<double*>(ref) || std::holds_alternative<std::int64_t*>(ref) ||
        std::holds_alternative<std::vector<double>*>(ref)) {
      d["range"] = p.range.text();
    }
    if (!p.choices.empty()) d["choices"] = p.choices;
    out.append(d);
  }
  return out;
}

}  // namespace

void bind_case(py::module_& m) {
  py::class_<TriaxialCase>(m, "Case",
                           "A triaxial case: every key of cases/README.md, read and set as case['section.key'].\n"
                           "Values are checked like the case file; a Case is always valid.")
      .def(py::init(&load), py::arg("path") = py::none(), py::kw_only(), py::arg("quick") = false, py::arg("set") = py::none(),
           "Case(path=None, *, quick=False, set=None): the case file at `path` (None: the built-in default case),\n"
           "its --quick variant if quick, then the keys in the dict `set` applied.")
      .def("__getitem__", [](const TriaxialCase& c, const std::string& key) { return case_value(c, find_case_key(key)); })
      .def("__setitem__", [](TriaxialCase& c, const std::string& key, py::handle value) { set_case_values(c, {{key, value}}); })
      .def("__contains__", [](const TriaxialCase&, const std::string& key) {
        for (const Parameter& p : triaxial::triaxial_parameters())
          if (p.key == key) return true;
        return false;
      })
      .def("set", [](TriaxialCase& c, const std::string& key, py::handle value) -> TriaxialCase& {
        set_case_values(c, {{key, value}});
        return c;
      }, py::arg("key"), py::arg("value"), py::return_value_policy::reference_internal,
         "Sets one key (checked); returns the case itself.")
      .def("update", [](TriaxialCase& c, const py::dict& values) -> TriaxialCase& {
        std::vector<std::pair<std::string, py::handle>> list;
        for (auto [key, value] : values) {
          if (!PyUnicode_Check(key.ptr())) throw py::type_error("case keys are strings like 'test.boundary', got " + shown(key));
          list.emplace_back(key.cast<std::string>(), value);
        }
        set_case_values(c, list);
        return c;
      }, py::arg("values"), py::return_value_policy::reference_internal,
         "Sets several keys at once and checks the result as a whole (for keys that constrain each other,\n"
         "e.g. specimen.radius_min and radius_max); on an error the case is unchanged.")
      .def("keys", [](const TriaxialCase&) {
        std::vector<std::string> keys;
        for (const Parameter& p : triaxial::triaxial_parameters()) keys.push_back(p.key);
        return keys;
      })
      .def("to_dict", [](const TriaxialCase& c) {
        py::dict d;
        for (const Parameter& p : triaxial::triaxial_parameters()) d[py::str(p.key)] = case_value(c, p);
        return d;
      })
      .def("quick", &triaxial::quick_variant, "The --quick variant: ~150 particles, sheared to at most 3 %.")
      .def("copy", [](const TriaxialCase& c) { return c; })
      .def("to_toml", &triaxial::to_toml, "The case as TOML, every key with its unit and doc line.")
      .def("save", [](const TriaxialCase& c, const std::filesystem::path& path) { io::write_file_atomically(path, triaxial::to_toml(c)); },
           py::arg("path"), "Writes to_toml() to `path` (a case file flexmem reads back as this case).")
      .def_property_readonly("source", [](const TriaxialCase& c) { return c.source; }, "The case file read (\"\" = built-in).")
      .def("__repr__", [](const TriaxialCase& c) {
        return "<flexmem.Case " + c.run.name + " (" + (c.source.empty() ? std::string("built-in") : c.source) + "), boundary " +
               c.test.boundary + ">";
      });
  m.def("case_keys", &key_table, "Every case key: key, unit, doc, default, range (numbers) and choices (strings).");
}

}  // namespace flexmem::python

#include "triaxial/boundary_state.hpp"

#include "core/error.hpp"

namespace flexmem::triaxial {

void BoundaryState::put(const std::string& name, const std::vector<Eigen::Vector3d>& vectors) {
  Table t{3, {}};
  t.values.reserve(3 * vectors.size());
  for (const auto& v : vectors) t.values.insert(t.values.end(), {v.x(), v.y(), v.z()});
  put(name, std::move(t));
}

void BoundaryState::put(const std::string& name, const std::vector<int>& integers) {
  put(name, Table{1, std::vector<double>(integers.begin(), integers.end())});
}

const BoundaryState::Table& BoundaryState::table(const std::string& name, std::size_t columns) const {
  const auto it = tables_.find(name);
  if (it == tables_.end()) throw Error("checkpoint: the boundary state has no table '" + name + "'");
  if (it->second.columns != columns || it->second.values.size() % columns != 0)
    throw Error("checkpoint: the boundary state's table '" + name + "' has " + std::to_string(it->second.columns) +
                " columns, not " + std::to_string(columns));
  return it->second;
}

std::vector<Eigen::Vector3d> BoundaryState::vectors(const std::string& name) const {
  const std::vector<double>& v = table(name, 3).values;
  std::vector<Eigen::Vector3d> out(v.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
  return out;
}

std::vector<int> BoundaryState::integers(const std::string& name) const {
  std::vector<int> out;
  for (double x : table(name, 1).values) out.push_back(static_cast<int>(x));
  return out;
}

double BoundaryState::scalar(const std::string& name) const {
  const std::vector<double>& v = table(name, 1).values;
  if (v.size() != 1) throw Error("checkpoint: the boundary state's '" + name + "' is not one number");
  return v[0];
}

}  // namespace flexmem::triaxial

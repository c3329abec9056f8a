#pragma once
// The state a lateral boundary keeps in a checkpoint, as plain named tables, so that the
// checkpoint file needs to know nothing about the boundary that wrote it.
#include <Eigen/Core>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace flexmem::triaxial {

// A boundary's own evolving state in a checkpoint: named tables of numbers (integers are exact in
// a double up to 2^53), written and read back as they are.
class BoundaryState {
 public:
  struct Table {
    std::size_t columns = 1;
    std::vector<double> values;  // row-major
  };
  void put(const std::string& name, Table table) { tables_[name] = std::move(table); }
  void put(const std::string& name, const std::vector<Eigen::Vector3d>& vectors);
  void put(const std::string& name, const std::vector<int>& integers);
  void put(const std::string& name, double value) { put(name, Table{1, {value}}); }

  // Each throws flexmem::Error naming a table that is missing or of the wrong shape.
  const Table& table(const std::string& name, std::size_t columns) const;
  std::vector<Eigen::Vector3d> vectors(const std::string& name) const;
  std::vector<int> integers(const std::string& name) const;
  double scalar(const std::string& name) const;

  const std::map<std::string, Table>& tables() const { return tables_; }

 private:
  std::map<std::string, Table> tables_;
};

}  // namespace flexmem::triaxial

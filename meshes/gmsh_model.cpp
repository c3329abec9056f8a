#include "meshes/gmsh_model.hpp"

#include <gmsh.h>

#include <algorithm>
#include <set>
#include <unordered_map>

#include "core/error.hpp"

namespace flexmem::meshes {
namespace {

constexpr int kTriangle3 = 2;  // gmsh element types
constexpr int kLine2 = 1;
constexpr int kPoint = 15;

}  // namespace

SurfaceMesh surface_mesh_from_gmsh_model(const std::string& what) {
  std::vector<std::size_t> element_tags, triangle_nodes;
  gmsh::model::mesh::getElementsByType(kTriangle3, element_tags, triangle_nodes);
  if (triangle_nodes.empty()) throw Error(what + ": the mesh has no 3-node triangles");

  // Keep only the nodes the triangles use, numbered from 0 in tag order.
  std::vector<std::size_t> used(triangle_nodes.begin(), triangle_nodes.end());
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  std::unordered_map<std::size_t, int> index;
  for (std::size_t i = 0; i < used.size(); ++i) index[used[i]] = static_cast<int>(i);

  SurfaceMesh mesh;
  mesh.nodes.resize(used.size());
  std::vector<std::size_t> node_tags;
  std::vector<double> coords, parametric;
  gmsh::model::mesh::getNodes(node_tags, coords, parametric, -1, -1, true, false);
  for (std::size_t i = 0; i < node_tags.size(); ++i) {
    auto it = index.find(node_tags[i]);
    if (it != index.end()) mesh.nodes[it->second] = {coords[3 * i], coords[3 * i + 1], coords[3 * i + 2]};
  }
  mesh.triangles.reserve(triangle_nodes.size() / 3);
  for (std::size_t e = 0; e + 2 < triangle_nodes.size(); e += 3) {
    mesh.triangles.push_back({index.at(triangle_nodes[e]), index.at(triangle_nodes[e + 1]), index.at(triangle_nodes[e + 2])});
  }

  gmsh::vectorpair groups;
  gmsh::model::getPhysicalGroups(groups);
  for (const auto& [dim, tag] : groups) {
    std::string name;
    gmsh::model::getPhysicalName(dim, tag, name);
    if (name.empty()) name = "group" + std::to_string(dim) + "_" + std::to_string(tag);
    if (dim == 2 && name == "membrane") continue;
    std::vector<std::size_t> tags;
    std::vector<double> unused;
    gmsh::model::mesh::getNodesForPhysicalGroup(dim, tag, tags, unused);
    std::set<int> set;
    for (std::size_t t : tags) {
      auto it = index.find(t);
      if (it != index.end()) set.insert(it->second);
    }
    auto& target = mesh.node_sets[name];
    target.insert(target.end(), set.begin(), set.end());
    std::sort(target.begin(), target.end());
    target.erase(std::unique(target.begin(), target.end()), target.end());
  }
  check_mesh(mesh, what);
  return mesh;
}

void surface_mesh_to_gmsh_model(const SurfaceMesh& mesh) {
  gmsh::clear();
  gmsh::model::add("flexmem");
  const int surface = gmsh::model::addDiscreteEntity(2);
  std::vector<std::size_t> tags(mesh.nodes.size());
  std::vector<double> coords;
  coords.reserve(3 * mesh.nodes.size());
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i) {
    tags[i] = i + 1;
    coords.insert(coords.end(), {mesh.nodes[i].x(), mesh.nodes[i].y(), mesh.nodes[i].z()});
  }
  gmsh::model::mesh::addNodes(2, surface, tags, coords);
  std::vector<std::size_t> triangle_nodes;
  triangle_nodes.reserve(3 * mesh.triangles.size());
  for (const auto& t : mesh.triangles)
    for (int v : t) triangle_nodes.push_back(static_cast<std::size_t>(v) + 1);
  gmsh::model::mesh::addElementsByType(surface, kTriangle3, {}, triangle_nodes);
  gmsh::model::setPhysicalName(2, gmsh::model::addPhysicalGroup(2, {surface}), "membrane");

  const std::vector<Edge> edges = unique_edges(mesh);
  for (const auto& [name, set] : mesh.node_sets) {
    std::vector<char> in_set(mesh.nodes.size(), 0);
    for (int v : set) in_set[v] = 1;
    std::vector<char> covered(mesh.nodes.size(), 0);
    std::vector<std::size_t> line_nodes;
    for (const Edge& e : edges) {
      if (in_set[e.nodes[0]] && in_set[e.nodes[1]]) {
        line_nodes.push_back(static_cast<std::size_t>(e.nodes[0]) + 1);
        line_nodes.push_back(static_cast<std::size_t>(e.nodes[1]) + 1);
        covered[e.nodes[0]] = covered[e.nodes[1]] = 1;
      }
    }
    std::vector<std::size_t> point_nodes;
    for (int v : set)
      if (!covered[v]) point_nodes.push_back(static_cast<std::size_t>(v) + 1);
    const int curve = gmsh::model::addDiscreteEntity(1);
    if (!line_nodes.empty()) gmsh::model::mesh::addElementsByType(curve, kLine2, {}, line_nodes);
    if (!point_nodes.empty()) gmsh::model::mesh::addElementsByType(curve, kPoint, {}, point_nodes);
    gmsh::model::setPhysicalName(1, gmsh::model::addPhysicalGroup(1, {curve}), name);
  }
}

}  // namespace flexmem::meshes

#pragma once
// The text of meshes/cylinder.geo, embedded at build time.
namespace flexmem::meshes {
const char* cylinder_geo_source();
}

#pragma once
// The latex membrane's constants and a general triangle tilted out of the xy plane, shared by the
// membrane-law tests (SVK and Biot).
#include <Eigen/Core>
#include <array>

namespace flexmem::testing {

inline constexpr double kMembraneE = 1.25e6, kMembraneNu = 0.2, kMembraneT = 3e-4;  // Pa, -, m
inline const std::array<Eigen::Vector3d, 3> kTiltedTriangle = {
    Eigen::Vector3d(0.001, 0.002, 0.0), Eigen::Vector3d(0.0025, 0.0021, 0.0003), Eigen::Vector3d(0.0012, 0.0034, -0.0002)};

}  // namespace flexmem::testing

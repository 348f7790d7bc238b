#pragma once
// Poses and support values of flat plate cores for the contact tests (test_contacts.cpp,
// test_crossing.cpp): random orientations and the largest extent of a core along a direction.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <random>

#include "twin/contact_normal.hpp"

namespace wavetank::twin::testing {

/// A uniformly random rotation (a normalised Gaussian quaternion).
inline Eigen::Matrix3d random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  return Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
}

/// Largest extent along the unit `dir` of a flat disc core of radius `a` (its support value).
inline double disc_support(const Pose& q, double a, const Eigen::Vector3d& dir) {
  const Eigen::Vector3d n = q.r.col(2);
  return q.x.dot(dir) + a * (dir - dir.dot(n) * n).norm();
}

/// Largest extent along the unit `dir` of a flat square core of half side `h`.
inline double square_support(const Pose& q, double h, const Eigen::Vector3d& dir) {
  return q.x.dot(dir) + h * (std::fabs(dir.dot(q.r.col(0))) + std::fabs(dir.dot(q.r.col(1))));
}

}  // namespace wavetank::twin::testing

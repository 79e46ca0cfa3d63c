#pragma once
// A point contact between a hand and an object, as the grasp metrics see it (Sec. III.B).
//
// Conventions (SynGrasp's SGgraspMatrix, MODEL-NOTES §2):
//  - positions in metres, in any frame fixed to the object's world; the object centre o is given
//    in the same frame;
//  - `normal` is the contact normal pointing INTO the object (the direction a pushing finger
//    applies force); the metric code normalises it and refuses a zero normal.
#include <Eigen/Core>
#include <vector>

namespace foldhand::model::grasp {

template <typename T>
using Vector3 = Eigen::Matrix<T, 3, 1>;

struct Contact {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // into the object
};

// The contacts of one grasp instance (any number, in any order).
using ContactSet = std::vector<Contact>;

// Contact centroid: the paper's default object centre. Zero for an empty set.
inline Eigen::Vector3d contact_centroid(const ContactSet& contacts) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (const Contact& c : contacts) s += c.position_m;
  return contacts.empty() ? s : Eigen::Vector3d(s / static_cast<double>(contacts.size()));
}

}  // namespace foldhand::model::grasp

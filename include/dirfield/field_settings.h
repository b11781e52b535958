/// \file field_settings.h
/// Values of named parameters shared by the field's steps (the wavefront, relaxation, guidance and the
/// analyses): how a direction is estimated from its neighbors, and which neighbors count.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_FIELD_SETTINGS_H
#define DIRFIELD_FIELD_SETTINGS_H

namespace dirfield {

/// How the wavefront computes a direction from the directed neighbors (named parameter
/// `direction_estimator`).
enum class Direction_estimator {
  average,    ///< the paper's Eq. 2: the weighted average
  linear_fit  ///< a weighted first-order fit evaluated at the point: removes the wavefront's lag (default)
};

/// Neighbors whose normals differ by more than this many degrees are left out of every average (the
/// default of the named parameter `normal_agreement_angle`): across a thin part, the other side's points
/// are neighbors in space but not on the surface.
constexpr double default_normal_agreement_degrees = 60;

}  // namespace dirfield

#endif  // DIRFIELD_FIELD_SETTINGS_H

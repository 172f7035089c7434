// Swapping the base texels of two structures (Sec. 5, Fig. 15): each surface gets the other's
// element shape, carried to all its texels as in replaceBaseTexel().
#pragma once

#include "nrg/edit/disc_parameterization.h"
#include "nrg/edit/texel_replacement.h"

#include <Eigen/Core>

namespace nrg {

/// A structure's element: its reference texel's cell (the texel's whole region) in the base
/// texel's frame, with the frame that normalizes it.
struct TexelElement {
  Positions V;                                       ///< the cell's vertices (mesh units, the reference texel's frame)
  Faces F;                                           ///< the cell's faces (a disc)
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< the centre, on the plane of the cell's border
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitX();     ///< towards the reference texel's first neighbour, in the plane
  Eigen::Vector3d e2 = Eigen::Vector3d::UnitY();     ///< normal × e1
  Eigen::Vector3d normal =
      Eigen::Vector3d::UnitZ();  ///< of the border's least-squares plane, on the surface's outer side
  double spacing = 1;            ///< the texels' spacing (mesh units): the unit of the frame
  /// The disc parameterization of the cell projected onto its border's plane (an element is a
  /// height field over it), turned to agree with (e1, e2).
  ParameterPositions uv;
};

/// The reference texel's element of a structure. Throws InvalidInputError when the texels have no
/// reference texel or it has no neighbour, TopologyError when its cell is not a disc.
[[nodiscard]] TexelElement texelElement(const Mesh& mesh, const TexelResult& texels);

/// The receiver's cell (its connectivity) with the donor's shape: each receiver vertex takes the
/// donor's point at the same disc parameter, moved from the donor's frame into the receiver's in
/// units of each one's spacing. Near the rim (parameter radius above `taperStart`) the change
/// blends back to the receiver's own cell, so that it vanishes on the border.
[[nodiscard]] Positions transplantElement(const TexelElement& receiver, const TexelElement& donor,
                                          double taperStart = 0.8);

/// Both edited surfaces of a swap.
struct TexelSwapResult {
  TexelReplaceResult a;  ///< surface A with B's element
  TexelReplaceResult b;  ///< surface B with A's element
};

/// Swaps the elements of two structures: A's texels get B's element shape and B's get A's (each
/// scaled to the receiver's spacing), through transplantElement() and replaceBaseTexel() with the
/// receiver's reference cell as the old base texel.
[[nodiscard]] TexelSwapResult swapBaseTexels(const Mesh& a, const TexelResult& texelsA, const Mesh& b,
                                             const TexelResult& texelsB, const TexelReplaceOptions& options = {});

}  // namespace nrg

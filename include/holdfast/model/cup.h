#pragma once
/// @file
/// A suction cup: its footprint (lip and rim), its relative lip stiffness and its vacuum circuit.

#include <string>
#include <utility>

#include "holdfast/geometry/footprint.h"

namespace holdfast {

/// A cup: its footprint (lip, rim, name) with its physics.
struct Cup : Footprint {
  /// A cup on the shared generator with no rim.
  Cup(Lip lip_in, double stiffness_in = 1.0, std::string name_in = {})
      : Footprint(std::move(lip_in), 0.0, std::move(name_in)), stiffness(stiffness_in) {}

  double stiffness = 1.0;  ///< relative lip stiffness k_i (> 0); all equal is the paper's case
  /// This cup's vacuum level relative to the gripper's operating level: vl_i = vacuum_ratio vl
  /// (docs/model.md "Normal pressure"). 1 for every cup on one shared generator (the default); a
  /// cup on its own circuit at level vl_i has vl_i / vl. vl_min and the vacuum needed are then the
  /// operating level at which the cups, every circuit scaled in proportion, start to lift.
  double vacuum_ratio = 1.0;
  /// The catalogue entry this cup came from, empty for a cup given by its geometry.
  std::string catalog_id;
  /// The vacuum circuit the cup is on (a name), for a lost cup (model/cup_loss.h): the cups of a
  /// named circuit are lost together. Empty: a circuit of its own (its own valve).
  std::string circuit;
};

}  // namespace holdfast

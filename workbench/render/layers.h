// The layers of a scene image (docs/design.md "Rendering"), each switchable:
// table (EUROBOT proportions, border, grid, metric scale), beacons (ID, code, colour),
// robots (footprint, heading), the turret's field-of-view cone, each beacon's angular
// window wedge, bearing rays (true vs measured, rejected shown as such), error ellipses
// with the Monte Carlo scatter, the precision heatmap with its colour bar, the legend, the
// caption, and insets that magnify what is too small to see (a 0.2 deg window, a 2 mm
// ellipse).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace beams::render {

enum class Layer : int {
  kTable = 0,
  kBeacons,
  kRobots,
  kFov,
  kWindows,
  kRays,
  kEllipses,
  kHeatmap,
  kLegend,
  kCaption,
  kInsets,
  kTrajectories,  // motion_layers.h: true and estimated paths (off by default)
  kShadows,       // motion_layers.h: occlusion shadows (off by default)
  kGhosts,        // motion_layers.h: ghost light paths (off by default)
};
inline constexpr int kLayerCount = 14;

// the name used on the command line and in scene files ("table", "beacons", ...).
const char* LayerName(Layer layer);
// all layer names, in enum order.
std::vector<std::string> LayerNames();

class LayerSet {
 public:
  LayerSet() = default;
  // every layer but the heatmap and the motion layers (the default of `beams render`).
  static LayerSet Default();
  static LayerSet All();

  bool has(Layer l) const { return (bits_ >> static_cast<int>(l)) & 1u; }
  LayerSet& set(Layer l, bool on = true) {
    if (on) bits_ |= 1u << static_cast<int>(l);
    else bits_ &= ~(1u << static_cast<int>(l));
    return *this;
  }
  bool operator==(const LayerSet&) const = default;

 private:
  uint32_t bits_ = 0;
};

// a layer list: names replace the base set, "+name" adds to it and "-name" removes from
// it; "all" and "none" are whole sets. Items may also be comma-separated in one string.
// False and *why ("unknown layer \"x\" (did you mean ...?); layers are ...") on a bad name.
bool ParseLayers(const std::vector<std::string>& items, LayerSet base, LayerSet* out, std::string* why);

}  // namespace beams::render

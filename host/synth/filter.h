// Filters of the frequency synthesizer (paper §2, Eq. 1 and the rule after
// it; DESIGN.md step 6):
//
//   f_M' = g_M (.) f_M  +  g_D (.) (f_M'i - f_Mi)
//
// g_M ("original") scales the original mesh's spectrum, g_D ("deformation")
// the spectrum of the proxy's deformation. Each is a gain per level, subband
// and channel, given as an ordered list of rules on top of all-ones; regions
// of the uv square (a disc, a polygon, or the proxy triangles around chosen
// proxy vertices, each with a soft edge) carry rules of their own on top of
// the global ones, and may name another wavelet (paper Fig. 5f-h: the region
// is then synthesized separately and blended in the signal domain).
//
// The JSON form and the presets are documented in docs/FILTERS.md.
#pragma once

#include <cstdint>
#include <glm/vec2.hpp>
#include <string>
#include <vector>

#include "host/synth/spectrum_layout.h"

namespace meshwave::synth {

// Bit masks for GainRule::bands / channels.
constexpr uint32_t band_bit(Subband band) {
  return 1u << static_cast<uint32_t>(band);
}
constexpr uint32_t kAllBands = 0xFu;
constexpr uint32_t kDetailBands = band_bit(Subband::LH) | band_bit(Subband::HL) | band_bit(Subband::HH);
constexpr uint32_t kAllChannels = 0x7u;  // bit 0 = x, 1 = y, 2 = z

// Sets the gain of every (level, band, channel) the rule selects.
struct GainRule {
  // Levels the rule applies to: 1 = finest, 2 = next...; -1 = coarsest,
  // -2 = the one before it. Empty: every level. A level the decomposition
  // does not have is skipped (the same filter works at any resolution).
  std::vector<int> levels;
  uint32_t bands = kAllBands;        // bits of band_bit(); LL exists at the coarsest level only
  uint32_t channels = kAllChannels;  // bits 0..2 = x, y, z
  double gain = 1.0;                 // the value the selected gains are set to
  bool multiply = false;             // true: multiply the current gain instead of setting it
};

enum class RegionShape { disc, polygon, proxy_vertices };

// A part of the uv square with gains of its own.
struct Region {
  RegionShape shape = RegionShape::disc;
  glm::dvec2 center{0.5, 0.5};           // disc: centre in uv
  double radius = 0.25;                  // disc: radius in uv
  std::vector<glm::dvec2> polygon;       // polygon: vertices in uv, either orientation, >= 3
  std::vector<uint32_t> proxy_vertices;  // proxy_vertices: the triangles incident to these
  // Width in uv over which the mask falls from 1 (on the shape) to 0 outside
  // it, with a smoothstep; 0 = hard edge.
  double soft_edge = 0.02;
  std::vector<GainRule> original;     // applied on top of the filter's global g_M rules
  std::vector<GainRule> deformation;  // applied on top of the filter's global g_D rules
  // Empty: the filter's wavelet, the region's gains blended per coefficient.
  // Otherwise a second synthesis in this wavelet, blended by the mask in the
  // signal domain.
  std::string wavelet;
  std::string label;  // "regions[2]" for messages
};

struct Filter {
  std::string name;                   // preset spec or file name, for reports
  std::string wavelet;                // empty: the caller's (--wavelet) choice
  std::vector<GainRule> original;     // g_M rules, in order, on top of all-ones
  std::vector<GainRule> deformation;  // g_D rules, in order, on top of all-ones
  std::vector<Region> regions;        // later regions blend over earlier ones
};

// The default filter's spec.
inline constexpr const char* kDefaultFilter = "smooth-deformation";

// Preset names with their argument form, for help texts and errors.
std::vector<std::string> preset_names();

// A preset: "identity", "smooth-deformation[=K]" (g_D = 0 on the details of
// the K finest levels, K = 3), "enhance-details[=K]" (g_M = K on the details
// of the 3 finest levels, K = 2, g_D as smooth-deformation),
// "smooth-details[=K]" (g_M = 0 on the details of the K finest levels,
// K = 2, g_D as smooth-deformation). Throws InputError naming the presets.
Filter preset_filter(const std::string& spec);

// Parses filter JSON (the text of a file, read by the caller:
// host/pipeline/filter_source.h); `source` names the file in messages and
// gives the filter its name (its file name). Throws InputError naming the
// offending key and the expected form.
Filter parse_filter_json(const std::string& text, const std::string& source);

// True when `spec` names a preset (its name before any "=K"), which
// pipeline::load_filter (host/pipeline/filter_source.h) takes before any file
// of that name.
bool is_filter_preset(const std::string& spec);

// Gains of one synthesis, resolved for a decomposition of `levels` levels.
// Index: ((level - 1) * 4 + band) * 3 + channel, for level 1..L (only the
// coarsest level's LL entry is used).
struct BandGains {
  uint32_t levels = 0;
  std::vector<float> original;     // g_M
  std::vector<float> deformation;  // g_D

  static std::size_t index(uint32_t level, Subband band, uint32_t channel) {
    return (std::size_t(level - 1) * kSubbandCount + static_cast<uint32_t>(band)) * kChannelCount + channel;
  }
  static std::size_t size(uint32_t levels) { return std::size_t(levels) * kSubbandCount * kChannelCount; }
  // All-ones gains: the identity filter.
  static BandGains ones(uint32_t levels);
};

// Applies `rules` in order to `gains` (one of BandGains' two arrays).
void apply_gain_rules(std::vector<float>& gains, uint32_t levels, const std::vector<GainRule>& rules);

// The filter's global gains for `levels` levels.
BandGains resolve_global_gains(const Filter& filter, uint32_t levels);
// A region's gains: the global gains with the region's rules on top.
BandGains resolve_region_gains(const Filter& filter, const Region& region, uint32_t levels);

}  // namespace meshwave::synth

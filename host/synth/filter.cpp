#include "host/synth/filter.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "host/common/errors.h"
#include "host/common/json_reader.h"

namespace meshwave::synth {

namespace {

using nlohmann::json;

// ---- presets -----------------------------------------------------------------

constexpr int kSmoothDeformationLevels = 3;
constexpr double kEnhanceGain = 2.0;
constexpr int kEnhanceLevels = 3;
constexpr int kSmoothDetailLevels = 2;

std::vector<int> finest_levels(int count) {
  std::vector<int> levels;
  for (int l = 1; l <= count; ++l) levels.push_back(l);
  return levels;
}

GainRule detail_rule(std::vector<int> levels, double gain) {
  GainRule rule;
  rule.levels = std::move(levels);
  rule.bands = kDetailBands;
  rule.gain = gain;
  return rule;
}

std::string presets_list() {
  std::string list;
  for (const auto& name : preset_names()) list += (list.empty() ? "" : ", ") + name;
  return list;
}

// Parses the "=K" part of a preset spec; `integer` demands a whole number >= 1.
double preset_argument(const std::string& spec, const std::string& argument, bool integer) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(argument, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  const bool ok = used == argument.size() && std::isfinite(value) &&
                  (integer ? (value >= 1 && value <= 30 && value == std::floor(value)) : value > 0);
  if (!ok)
    throw InputError(
        "filter '" + spec + "': expected " +
        (integer ? std::string("K a whole number of levels >= 1") : std::string("K a gain > 0")) +
        " after '='");
  return value;
}

// ---- JSON --------------------------------------------------------------------

class JsonReader : public JsonFieldReader {
 public:
  using JsonFieldReader::JsonFieldReader;

  glm::dvec2 uv(const json& value, const std::string& key) const {
    if (!value.is_array() || value.size() != 2 || !value[0].is_number() || !value[1].is_number())
      fail(key, "a uv point [u, v] of two numbers", &value);
    return {value[0].get<double>(), value[1].get<double>()};
  }

  std::vector<int> levels(const json& value, const std::string& key) const {
    const char* expected = "\"all\", a level number (1 = finest, -1 = coarsest) or a list of them";
    if (value.is_string()) {
      if (value.get<std::string>() == "all") return {};
      fail(key, expected, &value);
    }
    std::vector<int> out;
    auto one = [&](const json& v) {
      if (!v.is_number_integer() || v.get<long long>() == 0 || std::abs(v.get<long long>()) > 30)
        fail(key, expected, &value);
      out.push_back(static_cast<int>(v.get<long long>()));
    };
    if (value.is_array()) {
      if (value.empty()) fail(key, expected, &value);
      for (const auto& v : value) one(v);
    } else {
      one(value);
    }
    return out;
  }

  uint32_t bands(const json& value, const std::string& key) const {
    const char* expected = "\"all\", \"details\", a band name (ll, lh, hl, hh) or a list of band names";
    auto one = [&](const json& v) -> uint32_t {
      if (!v.is_string()) fail(key, expected, &value);
      const std::string name = v.get<std::string>();
      if (name == "all") return kAllBands;
      if (name == "details") return kDetailBands;
      Subband band;
      if (!parse_subband(name, band)) fail(key, expected, &value);
      return band_bit(band);
    };
    uint32_t bits = 0;
    if (value.is_array()) {
      if (value.empty()) fail(key, expected, &value);
      for (const auto& v : value) bits |= one(v);
    } else {
      bits = one(value);
    }
    return bits;
  }

  uint32_t channels(const json& value, const std::string& key) const {
    const char* expected = "a non-empty string of the channels x, y, z (e.g. \"xyz\" or \"z\")";
    if (!value.is_string() || value.get<std::string>().empty()) fail(key, expected, &value);
    uint32_t bits = 0;
    for (char c : value.get<std::string>()) {
      const char lower = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (lower < 'x' || lower > 'z') fail(key, expected, &value);
      bits |= 1u << (lower - 'x');
    }
    return bits;
  }

  std::vector<GainRule> gains(const json& value, const std::string& key) const {
    const char* expected =
        "a gain (number) or a list of rules {\"gain\", \"levels\", \"bands\", \"channels\"}";
    std::vector<GainRule> rules;
    if (value.is_number()) {
      GainRule rule;
      rule.gain = number(value, key, expected);
      rules.push_back(rule);
      return rules;
    }
    if (!value.is_array()) fail(key, expected, &value);
    for (std::size_t i = 0; i < value.size(); ++i) {
      const std::string where = key + "[" + std::to_string(i) + "]";
      const json& r = value[i];
      if (!r.is_object())
        fail(where, "a rule object {\"gain\": number, \"levels\", \"bands\", \"channels\"}", &r);
      only_keys(r, where, {"gain", "scale", "levels", "bands", "channels"});
      GainRule rule;
      const bool has_gain = r.contains("gain"), has_scale = r.contains("scale");
      if (has_gain == has_scale)
        fail(where + ".gain", "exactly one of \"gain\" (set) or \"scale\" (multiply), a number");
      if (has_gain) {
        rule.gain = number(r["gain"], where + ".gain", "a number");
      } else {
        rule.gain = number(r["scale"], where + ".scale", "a number");
        rule.multiply = true;
      }
      if (r.contains("levels")) rule.levels = levels(r["levels"], where + ".levels");
      if (r.contains("bands")) rule.bands = bands(r["bands"], where + ".bands");
      if (r.contains("channels")) rule.channels = channels(r["channels"], where + ".channels");
      rules.push_back(rule);
    }
    return rules;
  }

  std::string wavelet(const json& value, const std::string& key) const {
    if (!value.is_string() || value.get<std::string>().empty())
      fail(key, "a wavelet family name (haar, db2, db3, db4, cdf97)", &value);
    return value.get<std::string>();
  }

  Region region(const json& value, const std::string& where) const {
    if (!value.is_object())
      fail(where, "a region object with one of \"disc\", \"polygon\", \"proxy_vertices\"", &value);
    only_keys(value, where,
              {"disc", "polygon", "proxy_vertices", "soft_edge", "original", "deformation", "wavelet"});
    Region region;
    region.label = where;
    const int shapes =
        int(value.contains("disc")) + int(value.contains("polygon")) + int(value.contains("proxy_vertices"));
    if (shapes != 1)
      fail(where, "exactly one shape key: \"disc\", \"polygon\" or \"proxy_vertices\" (found " +
                      std::to_string(shapes) + ")");
    if (value.contains("disc")) {
      const json& d = value["disc"];
      const std::string key = where + ".disc";
      if (!d.is_object()) fail(key, "{\"center\": [u, v], \"radius\": r}", &d);
      only_keys(d, key, {"center", "radius"});
      if (!d.contains("center")) fail(key + ".center", "a uv point [u, v] (missing)");
      if (!d.contains("radius")) fail(key + ".radius", "a radius > 0 in uv units (missing)");
      region.shape = RegionShape::disc;
      region.center = uv(d["center"], key + ".center");
      region.radius = number(d["radius"], key + ".radius", "a radius > 0 in uv units");
      if (region.radius <= 0) fail(key + ".radius", "a radius > 0 in uv units", &d["radius"]);
    } else if (value.contains("polygon")) {
      const json& p = value["polygon"];
      const std::string key = where + ".polygon";
      if (!p.is_array() || p.size() < 3) fail(key, "a list of at least 3 uv points [[u, v], ...]", &p);
      region.shape = RegionShape::polygon;
      for (std::size_t i = 0; i < p.size(); ++i)
        region.polygon.push_back(uv(p[i], key + "[" + std::to_string(i) + "]"));
      double area = 0;
      for (std::size_t i = 0; i < region.polygon.size(); ++i) {
        const auto& a = region.polygon[i];
        const auto& b = region.polygon[(i + 1) % region.polygon.size()];
        area += a.x * b.y - a.y * b.x;
      }
      if (std::abs(area) < 1e-12) fail(key, "a polygon of non-zero area", &p);
    } else {
      const json& p = value["proxy_vertices"];
      const std::string key = where + ".proxy_vertices";
      const char* expected = "a non-empty list of proxy vertex indices (integers >= 0)";
      if (!p.is_array() || p.empty()) fail(key, expected, &p);
      region.shape = RegionShape::proxy_vertices;
      for (const auto& v : p) {
        if (!v.is_number_integer() || v.get<long long>() < 0 || v.get<long long>() > 0xFFFFFFFFll)
          fail(key, expected, &v);
        region.proxy_vertices.push_back(static_cast<uint32_t>(v.get<long long>()));
      }
    }
    if (value.contains("soft_edge")) {
      region.soft_edge = number(value["soft_edge"], where + ".soft_edge", "a width >= 0 in uv units");
      if (region.soft_edge < 0 || region.soft_edge > 1)
        fail(where + ".soft_edge", "a width in uv units in [0, 1]", &value["soft_edge"]);
    }
    if (value.contains("original")) region.original = gains(value["original"], where + ".original");
    if (value.contains("deformation"))
      region.deformation = gains(value["deformation"], where + ".deformation");
    if (value.contains("wavelet")) region.wavelet = wavelet(value["wavelet"], where + ".wavelet");
    return region;
  }
};

}  // namespace

// ---- presets -----------------------------------------------------------------

std::vector<std::string> preset_names() {
  return {"identity", "smooth-deformation[=K]", "enhance-details[=K]", "smooth-details[=K]"};
}

Filter preset_filter(const std::string& spec) {
  const std::size_t eq = spec.find('=');
  const std::string name = spec.substr(0, eq);
  const bool has_argument = eq != std::string::npos;
  const std::string argument = has_argument ? spec.substr(eq + 1) : "";
  Filter filter;
  filter.name = spec;
  auto smooth_deformation = [&](int levels) {
    filter.deformation.push_back(detail_rule(finest_levels(levels), 0.0));
  };
  if (name == "identity") {
    if (has_argument) throw InputError("filter '" + spec + "': identity takes no argument");
  } else if (name == "smooth-deformation") {
    smooth_deformation(has_argument ? static_cast<int>(preset_argument(spec, argument, true))
                                    : kSmoothDeformationLevels);
  } else if (name == "enhance-details") {
    const double gain = has_argument ? preset_argument(spec, argument, false) : kEnhanceGain;
    filter.original.push_back(detail_rule(finest_levels(kEnhanceLevels), gain));
    smooth_deformation(kSmoothDeformationLevels);
  } else if (name == "smooth-details") {
    const int levels =
        has_argument ? static_cast<int>(preset_argument(spec, argument, true)) : kSmoothDetailLevels;
    filter.original.push_back(detail_rule(finest_levels(levels), 0.0));
    smooth_deformation(kSmoothDeformationLevels);
  } else {
    throw InputError("unknown filter preset '" + spec + "' (presets: " + presets_list() +
                     "; or the path of a filter JSON file)");
  }
  return filter;
}

Filter parse_filter_json(const std::string& text, const std::string& source) {
  json root = parse_json_document(text, source);
  JsonReader reader(source);
  if (!root.is_object())
    reader.fail("(top level)",
                "an object with \"preset\", \"wavelet\", \"original\", \"deformation\", \"regions\"", &root);
  reader.only_keys(root, "", {"preset", "wavelet", "original", "deformation", "regions"});
  Filter filter;
  if (root.contains("preset")) {
    const json& p = root["preset"];
    if (!p.is_string()) reader.fail("preset", "a preset name (" + presets_list() + ")", &p);
    try {
      filter = preset_filter(p.get<std::string>());
    } catch (const InputError& e) {
      throw InputError(source + ": \"preset\": " + e.what());
    }
  }
  filter.name = std::filesystem::path(source).filename().string();
  if (root.contains("wavelet")) filter.wavelet = reader.wavelet(root["wavelet"], "wavelet");
  if (root.contains("original")) {
    auto rules = reader.gains(root["original"], "original");
    filter.original.insert(filter.original.end(), rules.begin(), rules.end());
  }
  if (root.contains("deformation")) {
    auto rules = reader.gains(root["deformation"], "deformation");
    filter.deformation.insert(filter.deformation.end(), rules.begin(), rules.end());
  }
  if (root.contains("regions")) {
    const json& regions = root["regions"];
    if (!regions.is_array()) reader.fail("regions", "a list of region objects", &regions);
    for (std::size_t i = 0; i < regions.size(); ++i)
      filter.regions.push_back(reader.region(regions[i], "regions[" + std::to_string(i) + "]"));
  }
  return filter;
}

bool is_filter_preset(const std::string& spec) {
  const std::string name = spec.substr(0, spec.find('='));
  for (const char* preset : {"identity", "smooth-deformation", "enhance-details", "smooth-details"})
    if (name == preset) return true;
  return false;
}

// ---- gains -------------------------------------------------------------------

BandGains BandGains::ones(uint32_t levels) {
  BandGains g;
  g.levels = levels;
  g.original.assign(size(levels), 1.0f);
  g.deformation.assign(size(levels), 1.0f);
  return g;
}

void apply_gain_rules(std::vector<float>& gains, uint32_t levels, const std::vector<GainRule>& rules) {
  for (const GainRule& rule : rules) {
    std::vector<uint32_t> selected;
    if (rule.levels.empty()) {
      for (uint32_t l = 1; l <= levels; ++l) selected.push_back(l);
    } else {
      for (int l : rule.levels) {
        const int level = l > 0 ? l : static_cast<int>(levels) + 1 + l;  // -1 = coarsest
        if (level >= 1 && level <= static_cast<int>(levels)) selected.push_back(static_cast<uint32_t>(level));
      }
    }
    for (uint32_t level : selected) {
      for (uint32_t b = 0; b < kSubbandCount; ++b) {
        if (!(rule.bands & (1u << b))) continue;
        if (Subband(b) == Subband::LL && level != levels) continue;
        for (uint32_t c = 0; c < kChannelCount; ++c) {
          if (!(rule.channels & (1u << c))) continue;
          float& g = gains[BandGains::index(level, Subband(b), c)];
          g = rule.multiply ? static_cast<float>(g * rule.gain) : static_cast<float>(rule.gain);
        }
      }
    }
  }
}

BandGains resolve_global_gains(const Filter& filter, uint32_t levels) {
  BandGains g = BandGains::ones(levels);
  apply_gain_rules(g.original, levels, filter.original);
  apply_gain_rules(g.deformation, levels, filter.deformation);
  return g;
}

BandGains resolve_region_gains(const Filter& filter, const Region& region, uint32_t levels) {
  BandGains g = resolve_global_gains(filter, levels);
  apply_gain_rules(g.original, levels, region.original);
  apply_gain_rules(g.deformation, levels, region.deformation);
  return g;
}

}  // namespace meshwave::synth

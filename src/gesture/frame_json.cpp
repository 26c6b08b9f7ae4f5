#include "gesture/frame_json.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace ll::gesture {
namespace {

using nlohmann::json;

// Small typed accessors that record the first failure; `path` names the field for the error.
struct Reader {
  std::string& error;
  bool fail(const std::string& path, const char* what) {
    if (error.empty()) error = path + ": " + what;
    return false;
  }
  bool number(const json& o, const char* key, const std::string& path, double& v, bool required = true) {
    auto it = o.find(key);
    if (it == o.end() || it->is_null()) return required ? fail(path + key, "missing") : true;
    if (!it->is_number()) return fail(path + key, "expected a number");
    v = it->get<double>();
    if (!std::isfinite(v)) return fail(path + key, "expected a finite number");
    return true;
  }
  bool integer(const json& o, const char* key, const std::string& path, std::int64_t& v) {
    auto it = o.find(key);
    if (it == o.end()) return fail(path + key, "missing");
    if (!it->is_number_integer() && !it->is_number_unsigned()) return fail(path + key, "expected an integer");
    v = it->get<std::int64_t>();
    return true;
  }
  // The start both frame formats share: id, time (us) and rate under their keys, then the hands
  // array (nullptr and the error set when any of it is wrong).
  const json* frameStart(const json& j, const char* idKey, const char* timeKey, const char* fpsKey, HandFrame& out) {
    if (!j.is_object()) return fail("frame", "expected an object"), nullptr;
    out = HandFrame{};
    if (!integer(j, idKey, "", out.id) || !integer(j, timeKey, "", out.timestampUs) ||
        !number(j, fpsKey, "", out.frameRate, false))
      return nullptr;
    auto hs = j.find("hands");
    if (hs == j.end()) return fail("hands", "missing"), nullptr;
    if (!hs->is_array()) return fail("hands", "expected an array"), nullptr;
    return &*hs;
  }
  // Element i of an array of objects: its path prefix ("name[i].") or empty with the error set.
  std::string element(const json& a, const std::string& name, std::size_t i) {
    std::string p = name + "[" + std::to_string(i) + "]";
    if (!a[i].is_object()) return fail(p, "expected an object"), std::string{};
    return p + ".";
  }
  bool vec3(const json& o, const char* key, const std::string& path, Vec3& v, bool required = true) {
    auto it = o.find(key);
    if (it == o.end() || it->is_null()) return required ? fail(path + key, "missing") : true;
    if (!it->is_array() || it->size() != 3) return fail(path + key, "expected 3 finite numbers");
    for (int i = 0; i < 3; ++i) {
      const json& e = (*it)[std::size_t(i)];
      if (!e.is_number()) return fail(path + key, "expected 3 finite numbers");
      double d = e.get<double>();
      if (!std::isfinite(d)) return fail(path + key, "expected 3 finite numbers");
      v[i] = d;
    }
    return true;
  }
  bool unit(const json& o, const char* key, const std::string& path, Vec3& v) {
    if (!vec3(o, key, path, v)) return false;
    double l = length(v);
    if (!(l > 1e-6)) return fail(path + key, "expected a non-zero direction");
    v = v / l;
    return true;
  }
};

bool parseSide(const json& h, Reader& r, const std::string& path, const char* key, Side& s) {
  auto it = h.find(key);
  if (it == h.end()) return r.fail(path + key, "missing");
  if (!it->is_string()) return r.fail(path + key, "expected \"left\" or \"right\"");
  const auto& v = it->get_ref<const std::string&>();
  if (v == "left") s = Side::Left;
  else if (v == "right") s = Side::Right;
  else return r.fail(path + key, "expected \"left\" or \"right\"");
  return true;
}

// Hand i of a frame: its path prefix, id and side (the key of the side differs by format).
bool handStart(const json& hands, std::size_t i, Reader& r, const char* sideKey, std::string& p, Hand& hand) {
  p = r.element(hands, "hands", i);
  if (p.empty()) return false;
  std::int64_t id = 0;
  if (!r.integer(hands[i], "id", p, id)) return false;
  hand.id = int(id);
  return parseSide(hands[i], r, p, sideKey, hand.side);
}

}  // namespace

bool estimateExtended(const Hand& h, const Finger& f) {
  double along = dot(f.direction, h.direction);
  if (f.type == FingerType::Thumb) {
    // A tucked thumb points across the palm, towards the palm normal; an extended one away.
    return along > 0.3 && dot(f.direction, h.palmNormal) < 0.35;
  }
  return along > 0.6;  // within ~53 degrees of the hand direction
}

bool parseV6Frame(const json& j, HandFrame& out, std::string& error) {
  error.clear();
  Reader r{error};
  const json* hs = r.frameStart(j, "id", "timestamp", "currentFrameRate", out);
  if (!hs) return false;
  for (std::size_t i = 0; i < hs->size(); ++i) {
    const json& h = (*hs)[i];
    std::string p;
    Hand hand;
    if (!handStart(*hs, i, r, "type", p, hand)) return false;
    if (!r.vec3(h, "palmPosition", p, hand.palmPosition)) return false;
    if (!r.unit(h, "palmNormal", p, hand.palmNormal)) return false;
    if (!r.unit(h, "direction", p, hand.direction)) return false;
    if (!r.number(h, "grabStrength", p, hand.grabStrength, false)) return false;
    if (!r.number(h, "pinchStrength", p, hand.pinchStrength, false)) return false;
    if (!r.number(h, "confidence", p, hand.confidence, false)) return false;
    out.hands.push_back(std::move(hand));
  }
  auto ps = j.find("pointables");
  if (ps == j.end()) return r.fail("pointables", "missing");
  if (!ps->is_array()) return r.fail("pointables", "expected an array");
  for (std::size_t i = 0; i < ps->size(); ++i) {
    const json& q = (*ps)[i];
    std::string p = r.element(*ps, "pointables", i);
    if (p.empty()) return false;
    if (auto tool = q.find("tool"); tool != q.end() && tool->is_boolean() && tool->get<bool>()) continue;
    Finger f;
    std::int64_t id = 0, handId = 0, type = -1;
    if (!r.integer(q, "id", p, id)) return false;
    if (!r.integer(q, "handId", p, handId)) return false;
    f.id = int(id);
    if (q.contains("type")) {
      if (!r.integer(q, "type", p, type)) return false;
    } else {
      type = id % 10;  // packed recordings: pointable id = handId * 10 + type
    }
    if (type < 0 || type > 4) return r.fail(p + "type", "expected 0 (thumb) .. 4 (pinky)");
    f.type = FingerType(type);
    if (!r.vec3(q, "tipPosition", p, f.tipPosition)) return false;
    if (!r.unit(q, "direction", p, f.direction)) return false;
    auto ext = q.find("extended");
    if (ext != q.end() && !ext->is_boolean()) return r.fail(p + "extended", "expected true or false");
    Hand* owner = nullptr;
    for (auto& h : out.hands)
      if (h.id == handId) owner = &h;
    if (!owner) return r.fail(p + "handId", "names no hand of this frame");
    if (ext != q.end()) {
      f.extended = ext->get<bool>();
    } else {
      f.extended = estimateExtended(*owner, f);
      f.extendedFromService = false;
    }
    owner->fingers.push_back(f);
  }
  if (auto ib = j.find("interactionBox"); ib != j.end() && !ib->is_null()) {
    if (!ib->is_object()) return r.fail("interactionBox", "expected an object");
    if (!r.vec3(*ib, "center", "interactionBox.", out.interactionBox.center)) return false;
    if (!r.vec3(*ib, "size", "interactionBox.", out.interactionBox.size)) return false;
    for (int k = 0; k < 3; ++k)
      if (!(out.interactionBox.size[k] > 1.0)) return r.fail("interactionBox.size", "expected positive sizes");
    out.hasInteractionBox = true;
  }
  if (auto gs = j.find("gestures"); gs != j.end() && gs->is_array()) {
    // Reference labels only: a broken gesture is skipped, it does not reject the frame.
    for (const json& g : *gs) {
      if (!g.is_object() || !g.contains("type") || !g["type"].is_string() || !g.contains("id") ||
          !g["id"].is_number_integer())
        continue;
      ServiceGesture sg;
      sg.id = g["id"].get<int>();
      sg.type = g["type"].get<std::string>();
      if (g.contains("state") && g["state"].is_string()) sg.state = g["state"].get<std::string>();
      std::string ignored;
      Reader gr{ignored};
      gr.number(g, "progress", "", sg.progress, false);
      gr.number(g, "radius", "", sg.radius, false);
      gr.vec3(g, "normal", "", sg.normal, false);
      gr.vec3(g, "center", "", sg.center, false);
      for (const char* key : {"handIds", "pointableIds"}) {
        auto it = g.find(key);
        if (it == g.end() || !it->is_array()) continue;
        for (const json& v : *it)
          if (v.is_number_integer()) (key[0] == 'h' ? sg.handIds : sg.pointableIds).push_back(v.get<int>());
      }
      out.gestures.push_back(std::move(sg));
    }
  }
  return true;
}

MessageInfo parseMessage(std::string_view text, HandFrame& out) {
  MessageInfo info;
  json j = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    info.error = "not valid JSON";
    return info;
  }
  if (!j.is_object()) {
    info.error = "expected a JSON object";
    return info;
  }
  if (j.contains("version") && !j.contains("hands")) {
    if (!j["version"].is_number_integer()) {
      info.error = "version: expected an integer";
      return info;
    }
    info.kind = MessageKind::Version;
    info.version = j["version"].get<int>();
    if (j.contains("serviceVersion") && j["serviceVersion"].is_string())
      info.serviceVersion = j["serviceVersion"].get<std::string>();
    return info;
  }
  if (j.contains("event") && !j.contains("hands")) {
    info.kind = MessageKind::Event;
    return info;
  }
  if (parseV6Frame(j, out, info.error)) info.kind = MessageKind::Frame;
  return info;
}

json unpackV2Frame(const json& tmpl, const json& packed) {
  if (!tmpl.is_array() || !packed.is_array() || tmpl.size() != packed.size())
    throw std::runtime_error("packed frame: expected an array of " + std::to_string(tmpl.size()) + " fields");
  json o = json::object();
  for (std::size_t i = 0; i < tmpl.size(); ++i) {
    const json& key = tmpl[i];
    const json& val = packed[i];
    if (key.is_string()) {
      o[key.get<std::string>()] = val;
    } else if (key.is_object() && key.size() == 1) {
      const auto& name = key.begin().key();
      const json& sub = key.begin().value();
      if (sub.is_array() && sub.size() == 1 && sub[0].is_array()) {
        // A list of records, each packed with the inner template.
        if (!val.is_array()) throw std::runtime_error("packed frame: " + name + ": expected an array");
        json list = json::array();
        for (const json& rec : val) list.push_back(unpackV2Frame(sub[0], rec));
        o[name] = std::move(list);
      } else if (sub.is_array()) {
        o[name] = unpackV2Frame(sub, val);  // one record
      } else {
        throw std::runtime_error("packed frame: template field " + name + " not understood");
      }
    } else {
      throw std::runtime_error("packed frame: template field " + std::to_string(i) + " not understood");
    }
  }
  return o;
}

json frameToJson(const HandFrame& f) {
  auto v3 = [](const Vec3& v) { return json::array({v.x, v.y, v.z}); };
  json hands = json::array();
  for (const auto& h : f.hands) {
    json fingers = json::array();
    for (const auto& g : h.fingers)
      fingers.push_back({{"id", g.id}, {"type", int(g.type)}, {"tip", v3(g.tipPosition)},
                         {"dir", v3(g.direction)}, {"ext", g.extended}});
    hands.push_back({{"id", h.id}, {"side", sideName(h.side)}, {"palm", v3(h.palmPosition)},
                     {"normal", v3(h.palmNormal)}, {"dir", v3(h.direction)}, {"grab", h.grabStrength},
                     {"pinch", h.pinchStrength}, {"conf", h.confidence}, {"fingers", std::move(fingers)}});
  }
  json o = {{"t", f.timestampUs}, {"id", f.id}, {"hands", std::move(hands)}};
  if (f.frameRate > 0) o["fps"] = f.frameRate;
  if (f.hasInteractionBox) o["box"] = {{"center", v3(f.interactionBox.center)}, {"size", v3(f.interactionBox.size)}};
  return o;
}

bool parseOwnFrame(const json& j, HandFrame& out, std::string& error) {
  error.clear();
  Reader r{error};
  const json* hs = r.frameStart(j, "id", "t", "fps", out);
  if (!hs) return false;
  for (std::size_t i = 0; i < hs->size(); ++i) {
    const json& h = (*hs)[i];
    std::string p;
    Hand hand;
    if (!handStart(*hs, i, r, "side", p, hand)) return false;
    if (!r.vec3(h, "palm", p, hand.palmPosition) || !r.unit(h, "normal", p, hand.palmNormal) ||
        !r.unit(h, "dir", p, hand.direction) || !r.number(h, "grab", p, hand.grabStrength, false) ||
        !r.number(h, "pinch", p, hand.pinchStrength, false) || !r.number(h, "conf", p, hand.confidence, false))
      return false;
    auto fs = h.find("fingers");
    if (fs == h.end() || !fs->is_array()) return r.fail(p + "fingers", "expected an array");
    for (std::size_t k = 0; k < fs->size(); ++k) {
      const json& g = (*fs)[k];
      std::string q = r.element(*fs, p + "fingers", k);
      if (q.empty()) return false;
      Finger f;
      std::int64_t fid = 0, type = 0;
      if (!r.integer(g, "id", q, fid) || !r.integer(g, "type", q, type)) return false;
      if (type < 0 || type > 4) return r.fail(q + "type", "expected 0 (thumb) .. 4 (pinky)");
      f.id = int(fid);
      f.type = FingerType(type);
      if (!r.vec3(g, "tip", q, f.tipPosition) || !r.unit(g, "dir", q, f.direction)) return false;
      auto ext = g.find("ext");
      if (ext == g.end() || !ext->is_boolean()) return r.fail(q + "ext", "expected true or false");
      f.extended = ext->get<bool>();
      hand.fingers.push_back(f);
    }
    out.hands.push_back(std::move(hand));
  }
  if (auto ib = j.find("box"); ib != j.end()) {
    if (!ib->is_object() || !r.vec3(*ib, "center", "box.", out.interactionBox.center) ||
        !r.vec3(*ib, "size", "box.", out.interactionBox.size))
      return r.fail("box", "expected {center, size}");
    out.hasInteractionBox = true;
  }
  return true;
}

}  // namespace ll::gesture

// Parsing of v6 frames (Leap 2.x service and the Ultraleap bridge), malformed messages, packed
// playback frames and our JSON lines.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.hpp"
#include "gesture/frame_json.hpp"
#include "gesture/recording.hpp"

using namespace ll::gesture;
using nlohmann::json;

namespace {

// A minimal Leap 2.x frame: one right hand pointing, index extended.
json leapFrame() {
  json hand = {{"id", 7}, {"type", "right"}, {"palmPosition", {10, 200, 5}}, {"palmNormal", {0, -2, 0}},
               {"direction", {0, 0, -1}}, {"grabStrength", 0.1}, {"pinchStrength", 0.2}, {"confidence", 0.9}};
  json pts = json::array();
  for (int t = 0; t < 5; ++t)
    pts.push_back({{"id", 70 + t}, {"handId", 7}, {"type", t}, {"tipPosition", {double(t), 210.0, -50.0}},
                   {"direction", {0, 0, -1}}, {"extended", t == 1}, {"tool", false}});
  return {{"id", 123}, {"timestamp", 4000000}, {"currentFrameRate", 110.5}, {"hands", json::array({hand})},
          {"pointables", pts}, {"gestures", json::array()},
          {"interactionBox", {{"center", {0, 200, 0}}, {"size", {235, 235, 147}}}}};
}

}  // namespace

TEST(FrameJson, LeapServiceFrame) {
  HandFrame f;
  auto info = parseMessage(leapFrame().dump(), f);
  ASSERT_EQ(info.kind, MessageKind::Frame) << info.error;
  EXPECT_EQ(f.id, 123);
  EXPECT_EQ(f.timestampUs, 4000000);
  ASSERT_EQ(f.hands.size(), 1u);
  const Hand& h = f.hands[0];
  EXPECT_EQ(h.side, Side::Right);
  EXPECT_DOUBLE_EQ(h.palmPosition.y, 200);
  EXPECT_DOUBLE_EQ(h.palmNormal.y, -1);  // normalized
  EXPECT_DOUBLE_EQ(h.grabStrength, 0.1);
  ASSERT_EQ(h.fingers.size(), 5u);
  ASSERT_NE(h.finger(FingerType::Index), nullptr);
  EXPECT_TRUE(h.finger(FingerType::Index)->extended);
  EXPECT_FALSE(h.finger(FingerType::Ring)->extended);
  EXPECT_TRUE(f.hasInteractionBox);
  EXPECT_DOUBLE_EQ(f.interactionBox.size.z, 147);
}

TEST(FrameJson, UltraleapBridgeFrame) {
  // The bridge: no interactionBox, no gestures, no r/s/t; extra arm fields; timeVisible in s.
  json j = leapFrame();
  j.erase("interactionBox");
  j.erase("gestures");
  j["devices"] = json::array();
  j["hands"][0]["armBasis"] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  j["hands"][0]["elbow"] = {0, 0, 300};
  j["hands"][0]["wrist"] = {0, 180, 60};
  j["hands"][0]["palmWidth"] = 80;
  j["hands"][0]["timeVisible"] = 1.5;
  HandFrame f;
  auto info = parseMessage(j.dump(), f);
  ASSERT_EQ(info.kind, MessageKind::Frame) << info.error;
  EXPECT_FALSE(f.hasInteractionBox);
  EXPECT_TRUE(f.gestures.empty());
  EXPECT_EQ(f.hands.at(0).fingers.size(), 5u);

  HandFrame g;
  auto v = parseMessage(R"({"version":6})", g);
  EXPECT_EQ(v.kind, MessageKind::Version);
  EXPECT_EQ(v.version, 6);
  EXPECT_TRUE(v.serviceVersion.empty());
  auto s = parseMessage(R"({"serviceVersion":"2.3.1+33747","version":6})", g);
  EXPECT_EQ(s.kind, MessageKind::Version);
  EXPECT_EQ(s.serviceVersion, "2.3.1+33747");
  auto e = parseMessage(R"({"event":{"type":"deviceEvent","state":{"attached":true,"id":1,"streaming":true,"type":"peripheral"}}})", g);
  EXPECT_EQ(e.kind, MessageKind::Event);
}

TEST(FrameJson, MalformedFramesAreRejectedWithTheField) {
  HandFrame f;
  struct Case {
    std::string text, field;
  };
  std::vector<Case> cases;
  {
    std::string t = leapFrame().dump();
    auto p = t.find("[10,200,5]");
    ASSERT_NE(p, std::string::npos);
    cases.push_back({t.substr(0, p) + "[NaN,200,5]" + t.substr(p + 10), ""});  // NaN is not JSON
  }
  { json j = leapFrame(); j["hands"][0].erase("palmPosition"); cases.push_back({j.dump(), "hands[0].palmPosition"}); }
  { json j = leapFrame(); j["hands"][0]["grabStrength"] = "high"; cases.push_back({j.dump(), "hands[0].grabStrength"}); }
  { json j = leapFrame(); j["hands"][0]["type"] = "middle"; cases.push_back({j.dump(), "hands[0].type"}); }
  { json j = leapFrame(); j["pointables"][2]["handId"] = 99; cases.push_back({j.dump(), "pointables[2].handId"}); }
  { json j = leapFrame(); j["pointables"][1]["tipPosition"] = {1, 2}; cases.push_back({j.dump(), "pointables[1].tipPosition"}); }
  { json j = leapFrame(); j["hands"][0]["direction"] = {0, 0, 0}; cases.push_back({j.dump(), "hands[0].direction"}); }
  {
    std::string t = leapFrame().dump();
    auto p = t.find("[10,200,5]");
    ASSERT_NE(p, std::string::npos);
    cases.push_back({t.substr(0, p) + "[10,1e400,5]" + t.substr(p + 10), ""});  // out of range: a parse error
  }
  { json j = leapFrame(); j.erase("timestamp"); cases.push_back({j.dump(), "timestamp"}); }
  { json j = leapFrame(); j["hands"] = "none"; cases.push_back({j.dump(), "hands"}); }
  cases.push_back({"[1,2,3]", ""});
  cases.push_back({"{\"hands\":[", ""});
  for (const auto& c : cases) {
    auto info = parseMessage(c.text, f);
    EXPECT_EQ(info.kind, MessageKind::Malformed) << c.text;
    if (!c.field.empty()) {
      EXPECT_EQ(info.error.rfind(c.field, 0), 0u) << info.error;
    }
  }
}

TEST(FrameJson, PackedPlaybackFrame) {
  json tmpl = json::parse(R"(["id","timestamp",{"hands":[["id","type","direction","palmNormal","palmPosition","pinchStrength","grabStrength"]]},
    {"pointables":[["id","direction","handId","tipPosition"]]},{"interactionBox":["center","size"]}])");
  json packed = json::parse(R"([5,1000,[[8,"left",[0,0,-1],[0,-1,0],[0,150,0],0,0]],
    [[81,[0,0,-1],8,[0,160,-60]],[82,[0,-1,0],8,[10,140,-20]]],[[0,200,0],[200,200,150]]])");
  json obj = unpackV2Frame(tmpl, packed);
  HandFrame f;
  std::string err;
  ASSERT_TRUE(parseV6Frame(obj, f, err)) << err;
  ASSERT_EQ(f.hands.size(), 1u);
  EXPECT_EQ(f.hands[0].side, Side::Left);
  ASSERT_EQ(f.hands[0].fingers.size(), 2u);
  EXPECT_EQ(f.hands[0].fingers[0].type, FingerType::Index);   // from id % 10
  EXPECT_TRUE(f.hands[0].fingers[0].extended);                // along the hand direction
  EXPECT_FALSE(f.hands[0].fingers[0].extendedFromService);
  EXPECT_FALSE(f.hands[0].fingers[1].extended);               // curled down
  EXPECT_TRUE(f.hasInteractionBox);
  EXPECT_THROW(unpackV2Frame(tmpl, json::array({1, 2})), std::runtime_error);
}

TEST(FrameJson, JsonLinesRoundTripCountsBrokenLines) {
  HandFrame f;
  ASSERT_EQ(parseMessage(leapFrame().dump(), f).kind, MessageKind::Frame);
  std::ostringstream os;
  writeJsonLinesHeader(os, "ws://127.0.0.1:6437/v6.json");
  writeJsonLinesFrame(os, f);
  os << "{\"t\": 5, \"id\": 1, \"hands\": \"x\"}\n";  // wrong type
  os << "not json\n";
  f.timestampUs += 9000;
  writeJsonLinesFrame(os, f);
  Recording r = parseRecording(os.str(), "mem.jsonl");
  EXPECT_EQ(r.format, "layerlens-jsonl/1");
  ASSERT_EQ(r.frames.size(), 2u);
  EXPECT_EQ(r.malformed, 2);
  EXPECT_EQ(r.frames[1].timestampUs - r.frames[0].timestampUs, 9000);
  const Hand& h = r.frames[0].hands.at(0);
  EXPECT_NEAR(h.palmPosition.x, 10, 1e-9);
  EXPECT_EQ(h.fingers.size(), 5u);
  EXPECT_TRUE(h.finger(FingerType::Index)->extended);
  EXPECT_TRUE(r.frames[0].hasInteractionBox);
  EXPECT_THROW(parseRecording("{\"frames\": []}", "x.json"), ll::InputError);
  EXPECT_THROW(parseRecording("", "x.json"), ll::InputError);
  EXPECT_THROW(parseRecording("{\"metadata\":{\"formatVersion\":7},\"frames\":[]}", "x.json"), ll::Error);
}

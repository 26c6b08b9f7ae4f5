#include "gesture/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace ll::gesture {

std::vector<GestureEvent> replayEvents(const Recording& rec, const RecognizerParams& p) {
  Recognizer r(p);
  std::vector<GestureEvent> out;
  for (const auto& f : rec.frames) r.update(f, out);
  return out;
}

std::vector<CircleLabel> referenceCircles(const Recording& rec, const CircleMatchParams& m, bool counted) {
  std::map<int, CircleLabel> byId;
  if (rec.frames.empty()) return {};
  std::int64_t t0 = rec.frames.front().timestampUs;
  for (const auto& f : rec.frames) {
    double t = double(f.timestampUs - t0) * 1e-6;
    for (const auto& g : f.gestures) {
      if (g.type != "circle" || g.pointableIds.empty()) continue;
      auto [it, fresh] = byId.try_emplace(g.id);
      CircleLabel& c = it->second;
      if (fresh) {
        c.t0 = t;
        c.fingerId = g.pointableIds.front();
        c.handId = g.handIds.empty() ? c.fingerId / 10 : g.handIds.front();
      }
      c.t1 = t;
      c.progress = std::max(c.progress, g.progress);
      c.radius = std::max(c.radius, g.radius);
    }
  }
  std::vector<CircleLabel> out;
  for (auto& [id, c] : byId) {
    bool ok = c.progress >= m.minProgress && c.radius >= m.minRadius && c.t0 >= m.minFirstReportSeconds;
    if (ok == counted) out.push_back(c);
  }
  return out;
}

namespace {

bool overlaps(const CircleLabel& a, const CircleLabel& b, double slack) {
  return a.fingerId == b.fingerId && a.handId == b.handId && a.t0 <= b.t1 + slack && b.t0 <= a.t1 + slack;
}

struct MatchCount {
  int tp = 0, fp = 0, ignored = 0, hit = 0;
};

MatchCount match(const std::vector<CircleLabel>& dets, const std::vector<CircleLabel>& refs,
                 const std::vector<CircleLabel>& dontCare, double slack) {
  MatchCount m;
  std::vector<bool> refHit(refs.size(), false);
  for (const auto& d : dets) {
    bool tp = false;
    for (std::size_t i = 0; i < refs.size(); ++i)
      if (overlaps(d, refs[i], slack)) { tp = true; refHit[i] = true; }
    if (tp) { ++m.tp; continue; }
    bool ignored = false;
    for (const auto& c : dontCare) ignored |= overlaps(d, c, slack);
    if (ignored) ++m.ignored;
    else ++m.fp;
  }
  m.hit = int(std::count(refHit.begin(), refHit.end(), true));
  return m;
}

struct LensSample {
  double t;
  Vec3 lens, raw, tip;
};

// Raw tip speed (mm/s) at each sample, central difference over +-2 samples.
std::vector<bool> holding(const std::vector<LensSample>& s, double holdSpeed) {
  std::vector<bool> out(s.size(), false);
  for (std::size_t i = 0; i < s.size(); ++i) {
    std::size_t a = i >= 2 ? i - 2 : 0, b = std::min(s.size() - 1, i + 2);
    double dt = s[b].t - s[a].t;
    out[i] = dt > 0 && length(s[b].tip - s[a].tip) / dt < holdSpeed;
  }
  return out;
}

// Merges labels of one hand that overlap in time (within slack) into one interval per group.
std::vector<CircleLabel> groupByHand(std::vector<CircleLabel> v, double slack) {
  std::sort(v.begin(), v.end(), [](const CircleLabel& a, const CircleLabel& b) {
    return a.handId != b.handId ? a.handId < b.handId : a.t0 < b.t0;
  });
  std::vector<CircleLabel> out;
  for (const auto& c : v) {
    if (!out.empty() && out.back().handId == c.handId && c.t0 <= out.back().t1 + slack) {
      out.back().t1 = std::max(out.back().t1, c.t1);
      continue;
    }
    CircleLabel g = c;
    g.fingerId = -1;
    out.push_back(g);
  }
  return out;
}

double jitter(const std::vector<LensSample>& s, const std::vector<bool>& use, bool raw) {
  // Residual from the centred moving average over +-50 ms: tremor and tracking noise, not the
  // intended motion of the finger.
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!use[i]) continue;
    Vec3 avg{};
    int k = 0;
    for (std::size_t j = 0; j < s.size(); ++j)
      if (std::fabs(s[j].t - s[i].t) <= 0.05) { avg = avg + (raw ? s[j].raw : s[j].lens); ++k; }
    avg = avg / double(k);
    Vec3 d = (raw ? s[i].raw : s[i].lens) - avg;
    sum += d.x * d.x + d.y * d.y;
    ++n;
  }
  return n > 0 ? std::sqrt(sum / n) : 0.0;
}

}  // namespace

RecordingEval evaluateRecording(const Recording& rec, const RecognizerParams& p, const CircleMatchParams& m,
                                double holdSpeed) {
  RecordingEval ev;
  ev.name = rec.source;
  ev.frames = int(rec.frames.size());
  ev.malformed = rec.malformed;
  if (rec.frames.empty()) return ev;
  std::int64_t t0 = rec.frames.front().timestampUs;
  ev.seconds = double(rec.frames.back().timestampUs - t0) * 1e-6;
  Recognizer r(p);
  std::map<int, CircleDetector> detectors;  // one per pointable id (hand and finger)
  std::set<int> hands;
  std::vector<LensSample> lensSeries;
  std::vector<GestureEvent> events;
  double lx = 0.5, ly = 0.5;  // lens state: events are only sent on change, so hold the last
  const ScreenMapping& screen = p.screen;
  for (const auto& f : rec.frames) {
    double t = double(f.timestampUs - t0) * 1e-6;
    if (f.hands.size() >= 2) ++ev.twoHandFrames;
    for (const auto& h : f.hands) {
      hands.insert(h.id);
      for (const auto& g : h.fingers) {
        auto [it, fresh] = detectors.try_emplace(g.id, p.circle);
        if (auto c = it->second.update(t, g.tipPosition)) {
          CircleLabel d;
          d.handId = h.id;
          d.fingerId = g.id;
          d.t0 = c->t0;
          d.t1 = c->t1;
          d.progress = c->turns;
          d.radius = c->radius;
          ev.detections.push_back(d);
        }
      }
    }
    std::size_t before = events.size();
    r.update(f, events);
    bool model = false, lens = false;
    for (std::size_t i = before; i < events.size(); ++i) {
      const auto& e = events[i];
      model |= e.type == EventType::Model;
      lens |= e.type == EventType::Lens;
    }
    if (model && lens) ++ev.modelAndLensFrames;
    const Hand* lh = f.hand(r.lensSide());
    const Hand* mh = f.hand(r.modelSide());
    for (std::size_t i = before; i < events.size(); ++i)
      if (events[i].type == EventType::Lens) { lx = events[i].lensX; ly = events[i].lensY; }
    bool pointing = false, engaged = false;
    // The recognizer's view of the hands is private; rebuild it from the events so far.
    if (lh) {
      for (auto it = events.rbegin(); it != events.rend(); ++it)
        if (it->type == EventType::Pose && it->side == r.lensSide()) { pointing = r.steersLens(it->pose); break; }
    }
    for (auto it = events.rbegin(); it != events.rend(); ++it)
      if (it->type == EventType::Clutch && it->side == r.modelSide()) { engaged = it->engaged; break; }
    if (pointing && lh) {
      if (const Finger* idx = lh->finger(FingerType::Index)) {
        auto raw = screen.map(idx->tipPosition, &f);
        lensSeries.push_back({t, Vec3{lx * 512, ly * 512, 0}, Vec3{raw.x * 512, raw.y * 512, 0}, idx->tipPosition});
      }
    }
    if (pointing && engaged && mh) ++ev.bothHandsFrames;
  }
  ev.handIds.assign(hands.begin(), hands.end());
  for (const auto& e : events) {
    ev.eventsByType[eventTypeName(e.type)]++;
    if (e.type == EventType::Pose && e.pose != Pose::None) ev.posesFound[poseName(e.pose)]++;
    if (e.type == EventType::Layer) ++ev.layerEvents;
  }
  ev.lensFrames = int(lensSeries.size());
  auto hold = holding(lensSeries, holdSpeed);
  ev.holdFrames = int(std::count(hold.begin(), hold.end(), true));
  ev.lensJitterPx = jitter(lensSeries, hold, false);
  ev.rawJitterPx = jitter(lensSeries, hold, true);
  ev.references = referenceCircles(rec, m, true);
  auto dontCare = referenceCircles(rec, m, false);  // below the thresholds, or begun before the file
  MatchCount fm = match(ev.detections, ev.references, dontCare, m.slackSeconds);
  ev.truePositives = fm.tp;
  ev.falsePositives = fm.fp;
  ev.ignoredDetections = fm.ignored;
  ev.matchedReferences = fm.hit;
  auto hd = groupByHand(ev.detections, m.slackSeconds), hr = groupByHand(ev.references, m.slackSeconds),
       hdc = groupByHand(dontCare, m.slackSeconds);
  MatchCount hm = match(hd, hr, hdc, m.slackSeconds);
  ev.handDetections = int(hd.size());
  ev.handReferences = int(hr.size());
  ev.handTruePositives = hm.tp;
  ev.handFalsePositives = hm.fp;
  ev.handIgnored = hm.ignored;
  ev.handMatchedReferences = hm.hit;
  for (const auto& f : rec.frames) ev.labelled |= !f.gestures.empty();
  return ev;
}

}  // namespace ll::gesture

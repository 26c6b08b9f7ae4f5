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
        c.id = g.id;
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
      out.back().progress = std::max(out.back().progress, c.progress);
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

void CircleScore::add(const CircleScore& o) {
  truePositives += o.truePositives;
  falsePositives += o.falsePositives;
  ignored += o.ignored;
  referenceTurns += o.referenceTurns;
  foundTurns += o.foundTurns;
}

CircleScore matchCircles(const std::vector<CircleLabel>& dets, const std::vector<CircleLabel>& refs,
                         const std::vector<CircleLabel>& dontCare, double slack) {
  CircleScore m;
  m.found.assign(refs.size(), 0);
  for (const auto& r : refs) m.referenceTurns += r.turns();
  // Detections in the order they were emitted, each taking the earliest reference with a free turn.
  std::vector<std::size_t> order(dets.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return dets[a].t1 < dets[b].t1; });
  m.status.assign(dets.size(), MatchStatus::FalsePositive);
  for (std::size_t k : order) {
    const CircleLabel& d = dets[k];
    bool overlapsRef = false;
    for (std::size_t i = 0; i < refs.size() && m.status[k] != MatchStatus::TruePositive; ++i) {
      if (!overlaps(d, refs[i], slack)) continue;
      overlapsRef = true;
      if (m.found[i] < refs[i].turns()) {
        ++m.found[i];
        m.status[k] = MatchStatus::TruePositive;
      }
    }
    if (m.status[k] == MatchStatus::TruePositive) { ++m.truePositives; continue; }
    bool ignored = !overlapsRef && std::any_of(dontCare.begin(), dontCare.end(), [&](const CircleLabel& c) { return overlaps(d, c, slack); });
    m.status[k] = ignored ? MatchStatus::Ignored : MatchStatus::FalsePositive;
    ++(ignored ? m.ignored : m.falsePositives);
  }
  for (int f : m.found) m.foundTurns += f;
  return m;
}

namespace {

std::vector<CircleLabel> passing(const std::vector<CircleLabel>& candidates, double minAlignment, double maxPalmSwingDeg) {
  std::vector<CircleLabel> out;
  for (const auto& c : candidates)
    if (c.alignment >= minAlignment && c.palmSwingDeg <= maxPalmSwingDeg) out.push_back(c);
  return out;
}

}  // namespace

CircleScore scoreCircles(const RecordingEval& ev, double minAlignment, double maxPalmSwingDeg, const CircleMatchParams& m) {
  return matchCircles(passing(ev.candidates, minAlignment, maxPalmSwingDeg), ev.references, ev.dontCare, m.slackSeconds);
}

CircleThresholds selectCircleThresholds(const std::vector<const RecordingEval*>& train, const CircleMatchParams& m) {
  // Alignment 0 (off) and 0.80 .. 0.95 (37 .. 18 degrees between finger and axis); palm swing
  // from a steady hand to off. Ascending alignment and descending swing: the first best wins.
  std::vector<double> aligns{0};
  for (int i = 0; i <= 15; ++i) aligns.push_back(0.80 + 0.01 * i);
  const double swings[] = {180, 30, 20, 15, 12, 10, 9, 8, 7, 6, 5, 4};
  CircleThresholds best;
  best.trainF1 = -1;
  for (double a : aligns)
    for (double s : swings) {
      CircleScore total;
      for (const RecordingEval* ev : train) total.add(scoreCircles(*ev, a, s, m));
      if (total.f1() > best.trainF1 + 1e-12) best = {a, s, total.f1()};
    }
  return best;
}

std::vector<HeldOutSession> leaveOneSessionOut(const std::vector<RecordingEval>& evals, const CircleMatchParams& m) {
  std::vector<const RecordingEval*> labelled;
  for (const auto& ev : evals)
    if (ev.labelled) labelled.push_back(&ev);
  // Sessions: connected groups of overlapping service-clock ranges.
  std::vector<int> session(labelled.size(), -1);
  int sessions = 0;
  for (std::size_t i = 0; i < labelled.size(); ++i) {
    if (session[i] >= 0) continue;
    session[i] = sessions;
    for (bool grew = true; grew;) {
      grew = false;
      for (std::size_t j = 0; j < labelled.size(); ++j) {
        if (session[j] >= 0) continue;
        for (std::size_t k = 0; k < labelled.size(); ++k)
          if (session[k] == sessions && labelled[j]->firstUs <= labelled[k]->lastUs && labelled[k]->firstUs <= labelled[j]->lastUs) {
            session[j] = sessions;
            grew = true;
            break;
          }
      }
    }
    ++sessions;
  }
  std::vector<HeldOutSession> out;
  for (int s = 0; s < sessions; ++s) {
    HeldOutSession h;
    std::vector<const RecordingEval*> train, test;
    for (std::size_t i = 0; i < labelled.size(); ++i) (session[i] == s ? test : train).push_back(labelled[i]);
    h.chosen = selectCircleThresholds(train, m);
    for (const RecordingEval* ev : test) {
      h.recordings.push_back(ev->name);
      h.test.add(scoreCircles(*ev, h.chosen.minAlignment, h.chosen.maxPalmSwingDeg, m));
    }
    out.push_back(h);
  }
  return out;
}

RecordingEval evaluateRecording(const Recording& rec, const RecognizerParams& p, const CircleMatchParams& m,
                                double holdSpeed) {
  RecordingEval ev;
  ev.name = rec.source;
  ev.frames = int(rec.frames.size());
  ev.malformed = rec.malformed;
  if (rec.frames.empty()) return ev;
  std::int64_t t0 = rec.frames.front().timestampUs;
  ev.firstUs = t0;
  ev.lastUs = rec.frames.back().timestampUs;
  ev.seconds = double(rec.frames.back().timestampUs - t0) * 1e-6;
  Recognizer r(p);
  // Candidates: the geometric criteria only (the others accept or reject a found turn and do not
  // change which turns are found), so any thresholds can be scored afterwards.
  CircleParams geometric = p.circle;
  geometric.minAlignment = 0;
  geometric.maxPalmSwingDeg = 180;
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
        auto [it, fresh] = detectors.try_emplace(g.id, geometric);
        if (auto c = it->second.update(t, g.tipPosition, g.direction, h.palmNormal)) {
          CircleLabel d;
          d.handId = h.id;
          d.fingerId = g.id;
          d.t0 = c->t0;
          d.t1 = c->t1;
          d.progress = c->turns;
          d.radius = c->radius;
          d.alignment = c->alignment;
          d.palmSwingDeg = c->palmSwingDeg;
          ev.candidates.push_back(d);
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
  ev.dontCare = referenceCircles(rec, m, false);
  ev.detections = passing(ev.candidates, p.circle.minAlignment, p.circle.maxPalmSwingDeg);
  ev.circles = matchCircles(ev.detections, ev.references, ev.dontCare, m.slackSeconds);
  auto hd = groupByHand(ev.detections, m.slackSeconds), hr = groupByHand(ev.references, m.slackSeconds);
  ev.handDetections = int(hd.size());
  ev.handReferences = int(hr.size());
  ev.handCircles = matchCircles(hd, hr, groupByHand(ev.dontCare, m.slackSeconds), m.slackSeconds);
  for (const auto& f : rec.frames) ev.labelled |= !f.gestures.empty();
  return ev;
}

EvaluationSummary summarizeEvaluations(const std::vector<RecordingEval>& evals, const CircleMatchParams& m) {
  EvaluationSummary s;
  std::vector<const RecordingEval*> labelled;
  for (const RecordingEval& ev : evals) {
    if (ev.labelled) {
      s.total.add(ev.circles);
      s.hand.add(ev.handCircles);
      labelled.push_back(&ev);
    } else {
      s.unlabelledDetections += int(ev.detections.size());
    }
  }
  // How the pointing/palm thresholds generalize: chosen without the held-out session.
  s.sessions = leaveOneSessionOut(evals, m);
  for (const auto& h : s.sessions) s.loso.add(h.test);
  s.selectedOnAll = selectCircleThresholds(labelled, m);
  return s;
}

}  // namespace ll::gesture

// layerlens.gesture: a recording's gesture events and summary as the JSON text of
// `layerlens gesture replay` (gesture/event_json.hpp); the Python side parses it into dicts.
#include "bindings.hpp"
#include "gesture/evaluation.hpp"
#include "gesture/event_json.hpp"
#include "gesture/recording.hpp"

namespace ll::py_bind {

void registerGesture(py::module_& m) {
  m.def(
      "gesture_replay",
      [](const std::filesystem::path& path, bool leftHanded, bool summary) {
        std::vector<std::string> lines;
        py::gil_scoped_release nogil;
        gesture::Recording rec = gesture::readRecording(path);
        gesture::RecognizerParams p;
        p.leftHanded = leftHanded;
        for (const auto& e : gesture::replayEvents(rec, p)) lines.push_back(gesture::eventToJson(e).dump());
        if (summary) lines.push_back(gesture::summaryToJson(rec, gesture::evaluateRecording(rec, p)).dump());
        return lines;
      },
      py::arg("path"), py::arg("left_handed") = false, py::arg("summary") = false);
}

}  // namespace ll::py_bind

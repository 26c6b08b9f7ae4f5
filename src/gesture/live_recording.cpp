#include "gesture/live_recording.hpp"

#include <chrono>
#include <fstream>
#include <mutex>
#include <thread>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "gesture/recording.hpp"

namespace ll::gesture {

LiveRecordingResult recordLiveSession(const std::string& url, const std::filesystem::path& path,
                                      double seconds) {
  if (!(seconds > 0)) throw InputError("", "--seconds", "expected a positive duration");
  LiveRecordingResult r;
  writeAtomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream os(tmp, std::ios::binary);
    if (!os) throw Error(ErrorKind::Io, tmp.string() + ": cannot open for writing");
    writeJsonLinesHeader(os, url);
    std::mutex mu;
    LeapClientOptions o;
    o.url = url;
    LeapClient client(o, [&](const HandFrame& f) {
      std::lock_guard<std::mutex> lk(mu);
      writeJsonLinesFrame(os, f);
      ++r.frames;
    });
    client.start();
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    client.stop();
    r.stats = client.stats();
    os.flush();
    if (!os) throw Error(ErrorKind::Io, tmp.string() + ": write failed");
  });
  return r;
}

}  // namespace ll::gesture

#pragma once
// CPU time of this process's threads, for the frame statistics (--print-stats): the calling
// (GUI) thread, Mesa's llvmpipe rasteriser threads (software GL, as under Xvfb) and the rest
// (the render thread and its pool). Read from /proc/self/task (Linux); zeros where it is missing.
namespace ll::app {

struct ThreadCpuMs {
  double gui = 0, gl = 0, render = 0;
};
ThreadCpuMs threadCpuByRole();

}  // namespace ll::app
